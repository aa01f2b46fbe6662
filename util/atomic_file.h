// Writes that matter are atomic: the content goes to a temporary file beside the target, is
// flushed to disk, then renamed over the target, so a reader (or a run killed half-way) sees
// either the old file or the whole new one, never a half-written one.
#pragma once

#include <filesystem>
#include <string_view>

namespace gaitlab {

// Replaces `path` with `content` atomically. Throws Error (util/error.h) naming the path on any
// failure, leaving no temporary file behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Throws Error naming `path` when write_file_atomically(path, ...) cannot work because of the
// place itself: its folder is missing or not a folder, `path` is a folder, or no file can be
// created in the folder (read-only, no permission). Programs check every output this way
// before their work starts, so that a typo does not cost the whole run at its end; a later
// write still reports what happens then (a full disk).
void check_writable(const std::filesystem::path& path);

// The same for a folder a program will create if need be and write into (evolve --out,
// bench-physics --plots): an existing `dir` must be a folder one can create files in; a
// missing one, its nearest existing ancestor.
void check_writable_folder(const std::filesystem::path& dir);

}  // namespace gaitlab
