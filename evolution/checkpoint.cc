#include "evolution/checkpoint.h"

#include "util/atomic_file.h"
#include "util/hash.h"
#include "util/read_file.h"

namespace gaitlab {

namespace {
constexpr std::string_view kMagic = "GAITCKPT";
constexpr std::uint32_t kVersion = 1;
}  // namespace

std::string encode_checkpoint(const Checkpoint& c) {
  ByteWriter payload;
  payload.u64(c.config_hash);
  payload.str(c.robot_name);
  payload.u64(c.robot_hash);
  payload.str(c.backend);
  payload.u64(c.seed);
  payload.i64(c.next_generation);
  payload.u64(c.evaluations);
  payload.u64(c.failures);
  payload.f64(c.wall_s);
  payload.str(c.optimizer);
  payload.str(c.optimizer_state);

  ByteWriter out;
  out.raw(kMagic);
  out.u32(kVersion);
  out.u64(payload.bytes().size());
  out.raw(payload.bytes());
  out.u64(fnv1a64(payload.bytes()));
  return out.take();
}

Checkpoint decode_checkpoint(std::string_view bytes, std::string_view source) {
  const std::string at = std::string(source) + ": ";
  try {
    ByteReader in(bytes);
    if (bytes.size() < kMagic.size() || in.raw(kMagic.size()) != kMagic) {
      throw CheckpointError("not a gaitlab checkpoint (bad magic)");
    }
    const std::uint32_t version = in.u32();
    if (version != kVersion) {
      throw CheckpointError("checkpoint format version " + std::to_string(version) +
                            " is not supported (this build reads version " +
                            std::to_string(kVersion) + ")");
    }
    const std::uint64_t length = in.u64();
    if (length > in.remaining() || in.remaining() - length != 8) {
      throw CheckpointError("truncated or padded: the header says " + std::to_string(length) +
                            " payload bytes, the file holds " + std::to_string(in.remaining()) +
                            " bytes after the header (expected payload + 8 checksum bytes)");
    }
    const std::string_view payload_bytes = in.raw(length);
    const std::uint64_t checksum = in.u64();
    if (checksum != fnv1a64(payload_bytes)) {
      throw CheckpointError("checksum mismatch: the checkpoint is corrupt");
    }
    ByteReader p(payload_bytes);
    Checkpoint c;
    c.config_hash = p.u64();
    c.robot_name = p.str();
    c.robot_hash = p.u64();
    c.backend = p.str();
    c.seed = p.u64();
    const std::int64_t next = p.i64();
    if (next < 0 || next > (1LL << 30)) throw CheckpointError("bad generation number");
    c.next_generation = static_cast<int>(next);
    c.evaluations = p.u64();
    c.failures = p.u64();
    c.wall_s = p.f64();
    c.optimizer = p.str();
    c.optimizer_state = p.str();
    if (!p.at_end()) throw CheckpointError("unexpected bytes after the optimizer state");
    return c;
  } catch (const CheckpointError& e) {
    throw CheckpointError(at + e.what());
  }
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  write_file_atomically(path, encode_checkpoint(checkpoint));
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = read_file_bounded(path, kDataFileLimit);
  } catch (const FileReadError& e) {
    throw CheckpointError(path.string() + ": cannot read the checkpoint: " + e.reason());
  }
  return decode_checkpoint(bytes, path.string());
}

}  // namespace gaitlab
