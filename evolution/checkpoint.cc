#include "evolution/checkpoint.h"

#include "util/atomic_file.h"
#include "util/framed_bytes.h"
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

  return frame_bytes(kMagic, kVersion, payload.bytes());
}

Checkpoint decode_checkpoint(std::string_view bytes, std::string_view source) {
  const std::string at = std::string(source) + ": ";
  try {
    ByteReader p(unframe_bytes(bytes, kMagic, kVersion));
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
