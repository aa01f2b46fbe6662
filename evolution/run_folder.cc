#include "evolution/run_folder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "evolution/run.h"
#include "util/atomic_file.h"
#include "util/format.h"
#include "util/read_file.h"

namespace gaitlab {

namespace {

namespace fs = std::filesystem;

constexpr const char* kLogHeader = "generation,stage,best,median,mean,worst,evaluations,wall_s\n";
constexpr const char* kReportHeader = "generation,median_genome_fitness,failed\n";

// Shortest round-trip text of a double ("-inf" for the failed).
std::string num(double v) {
  return format_double(v);
}

// The file with `text` added at its end, replaced atomically, so that a kill or a full disk
// leaves the old file or the new one, never half a row. Rewriting a log of a few hundred rows
// costs microseconds against a generation's seconds.
void append_text(const fs::path& path, const std::string& text) {
  try {
    write_file_atomically(path, read_file(path) + text);
  } catch (const Error& e) {
    throw EvolveError(e.what());
  }
}

// Keeps the header and the complete rows of generations < next (a CSV whose first column is
// the generation); errors if rows are missing.
void cut_csv(const fs::path& path, const char* header, int next) {
  const std::string text = read_file(path);
  if (text.rfind(header, 0) != 0) {
    throw EvolveError(path.string() + ": not the header this run writes; cannot resume");
  }
  std::string kept = header;
  std::size_t pos = std::string(header).size();
  int expected = 0;  // rows cover generations 0, 1, ... in order
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a half-written last line
    const std::string line = text.substr(pos, end + 1 - pos);
    pos = end + 1;
    int g = -1;
    std::from_chars(line.data(), line.data() + line.size(), g);
    if (g >= next) break;
    if (g != expected) {
      throw EvolveError(path.string() + ": expected the row of generation " +
                        std::to_string(expected) + "; cannot resume");
    }
    ++expected;
    kept += line;
  }
  if (expected != next) {
    throw EvolveError(path.string() + ": holds " + std::to_string(expected) +
                      " generations, the checkpoint expects " + std::to_string(next) +
                      "; cannot resume");
  }
  write_file_atomically(path, kept);
}

}  // namespace

PoolStats pool_stats(std::span<const double> fitness) {
  std::vector<double> f(fitness.begin(), fitness.end());
  for (double& v : f) {
    if (std::isnan(v)) v = -std::numeric_limits<double>::infinity();
  }
  std::sort(f.begin(), f.end());
  const std::size_t n = f.size();
  PoolStats s;
  s.best = f.back();
  s.worst = f.front();
  s.median = n % 2 == 1 ? f[n / 2] : 0.5 * (f[n / 2 - 1] + f[n / 2]);
  if (std::isnan(s.median)) s.median = -std::numeric_limits<double>::infinity();  // -inf + inf
  double sum = 0.0;
  int finite = 0;
  for (double v : f) {
    if (std::isfinite(v)) {
      sum += v;
      ++finite;
    }
  }
  s.mean = finite > 0 ? sum / finite : -std::numeric_limits<double>::infinity();
  return s;
}

std::string read_file(const fs::path& path) {
  try {
    return read_file_bounded(path, kDataFileLimit);
  } catch (const FileReadError& e) {
    throw EvolveError(e.what());
  }
}

void RunFolder::set_up(int first, bool resuming, std::string_view config_toml,
                       const std::optional<std::string>& robot_text) const {
  fs::create_directories(dir_);
  remove_temporaries();
  if (resuming) {
    cut_csv(log(), kLogHeader, first);
    cut_csv(report(), kReportHeader, first);
  } else {
    write_file_atomically(log(), kLogHeader);
    write_file_atomically(report(), kReportHeader);
  }
  write_file_atomically(config(), config_toml);
  if (robot_text) write_file_atomically(robot_copy(), *robot_text);
}

// Temporaries of a killed session's atomic writes ("NAME.tmp.PID") are never complete.
void RunFolder::remove_temporaries() const {
  for (const auto& entry : fs::directory_iterator(dir_)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) {
      fs::remove(entry.path());
    }
  }
}

void RunFolder::append(const GenerationRecord& r) const {
  std::ostringstream row;
  row << r.generation << ',' << stage_name(r.stage) << ',' << num(r.stats.best) << ','
      << num(r.stats.median) << ',' << num(r.stats.mean) << ',' << num(r.stats.worst) << ','
      << r.evaluations << ',' << num(std::round(r.wall_s * 1000.0) / 1000.0) << '\n';
  append_text(log(), row.str());
  append_text(report(), std::to_string(r.generation) + ',' + num(r.median_genome_fitness) + ',' +
                            std::to_string(r.failed) + '\n');
}

}  // namespace gaitlab
