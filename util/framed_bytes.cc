#include "util/framed_bytes.h"

#include "util/bytes.h"
#include "util/hash.h"

namespace gaitlab {

std::string frame_bytes(std::string_view magic, std::uint32_t version, std::string_view payload) {
  ByteWriter out;
  out.raw(magic);
  out.u32(version);
  out.u64(payload.size());
  out.raw(payload);
  out.u64(fnv1a64(payload));
  return out.take();
}

std::string_view unframe_bytes(std::string_view bytes, std::string_view magic,
                               std::uint32_t version) {
  ByteReader in(bytes);
  if (bytes.size() < magic.size() || in.raw(magic.size()) != magic) {
    throw CheckpointError("not a gaitlab checkpoint (bad magic)");
  }
  const std::uint32_t found = in.u32();
  if (found != version) {
    throw CheckpointError("checkpoint format version " + std::to_string(found) +
                          " is not supported (this build reads version " + std::to_string(version) +
                          ")");
  }
  const std::uint64_t length = in.u64();
  if (length > in.remaining() || in.remaining() - length != 8) {
    throw CheckpointError("truncated or padded: the header says " + std::to_string(length) +
                          " payload bytes, the file holds " + std::to_string(in.remaining()) +
                          " bytes after the header (expected payload + 8 checksum bytes)");
  }
  const std::string_view payload = in.raw(length);
  if (in.u64() != fnv1a64(payload)) {
    throw CheckpointError("checksum mismatch: the checkpoint is corrupt");
  }
  return payload;
}

}  // namespace gaitlab
