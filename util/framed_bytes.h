// The frame of a binary state file (a run's checkpoint): 8 bytes of magic naming the kind of
// file, a u32 format version, the payload's length (u64), the payload, and the FNV-1a 64 of the
// payload (u64), little-endian (util/bytes.h). Reading checks all of it, so a file of another
// kind, another version, cut short, padded or corrupt is refused, never half-read.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace gaitlab {

// `magic` is 8 bytes ("GAITCKPT").
std::string frame_bytes(std::string_view magic, std::uint32_t version, std::string_view payload);

// The payload of `bytes` (a view into it); throws CheckpointError (util/bytes.h): "not a
// gaitlab checkpoint (bad magic)", "checkpoint format version V is not supported (...)",
// "truncated or padded: ...", "checksum mismatch: the checkpoint is corrupt".
std::string_view unframe_bytes(std::string_view bytes, std::string_view magic,
                               std::uint32_t version);

}  // namespace gaitlab
