#include "learning/checkpoint.h"

#include "util/atomic_file.h"
#include "util/bytes.h"
#include "util/framed_bytes.h"
#include "util/read_file.h"

namespace gaitlab {
namespace {
constexpr std::string_view kMagic = "GAITQLRN";
constexpr std::uint32_t kVersion = 1;
}  // namespace

std::string encode_learn_checkpoint(const LearnCheckpoint& c) {
  ByteWriter p;
  p.u64(c.config_hash);
  p.str(c.robot_name);
  p.u64(c.robot_hash);
  p.str(c.backend);
  p.u64(c.seed);
  p.i64(c.episodes);
  p.i64(c.batches);
  p.u64(c.failures);
  p.f64(c.wall_s);
  p.str(c.learner);
  return frame_bytes(kMagic, kVersion, p.bytes());
}

LearnCheckpoint decode_learn_checkpoint(std::string_view bytes, std::string_view source) {
  try {
    ByteReader p(unframe_bytes(bytes, kMagic, kVersion));
    LearnCheckpoint c;
    c.config_hash = p.u64();
    c.robot_name = p.str();
    c.robot_hash = p.u64();
    c.backend = p.str();
    c.seed = p.u64();
    const std::int64_t episodes = p.i64();
    if (episodes < 0 || episodes > (1LL << 30)) throw CheckpointError("bad episode count");
    c.episodes = static_cast<int>(episodes);
    const std::int64_t batches = p.i64();
    if (batches < 0 || batches > episodes) throw CheckpointError("bad batch count");
    c.batches = static_cast<int>(batches);
    c.failures = p.u64();
    c.wall_s = p.f64();
    c.learner = p.str();
    if (!p.at_end()) throw CheckpointError("unexpected bytes after the learner's state");
    return c;
  } catch (const CheckpointError& e) {
    throw with_context(e, source);
  }
}

void write_learn_checkpoint(const std::filesystem::path& path, const LearnCheckpoint& c) {
  write_file_atomically(path, encode_learn_checkpoint(c));
}

LearnCheckpoint read_learn_checkpoint(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = read_file_bounded(path, kDataFileLimit);
  } catch (const FileReadError& e) {
    throw CheckpointError(path.string() + ": cannot read the checkpoint: " + e.reason());
  }
  return decode_learn_checkpoint(bytes, path.string());
}

}  // namespace gaitlab
