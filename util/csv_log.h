// A run folder's CSV logs (evolve's log.csv and report.csv, learn's log.csv): one row per
// generation or batch, numbered from 0 in the first column, each row added atomically, and cut
// back to a checkpoint's rows when a killed run resumes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace gaitlab {

// The file with `text` added at its end, replaced atomically, so that a kill or a full disk
// leaves the old file or the new one, never half a row. Rewriting a log of a few hundred rows
// costs microseconds against a generation's seconds. Throws Error naming the file.
void append_to_file(const std::filesystem::path& path, std::string_view text);

// Keeps `header` and the complete rows numbered 0 .. next - 1 (first column) of a log that must
// begin with `header`; a half-written last line is dropped. Throws Error naming the file ("...;
// cannot resume") when the header differs or rows are missing or out of order; `row` and `rows`
// name them in the message ("generation", "generations").
void cut_csv_rows(const std::filesystem::path& path, std::string_view header, int next,
                  std::string_view row, std::string_view rows);

// Removes from `dir` the temporaries of a killed session's atomic writes (util/atomic_file.h's
// "NAME.tmp.XXXXXX"), which are never complete.
void remove_atomic_temporaries(const std::filesystem::path& dir);

}  // namespace gaitlab
