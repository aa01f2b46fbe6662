#include "evolution/run_folder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "evolution/run.h"
#include "util/atomic_file.h"
#include "util/csv_log.h"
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

void append_text(const fs::path& path, const std::string& text) {
  try {
    append_to_file(path, text);
  } catch (const Error& e) {
    throw EvolveError(e.what());
  }
}

void cut_csv(const fs::path& path, const char* header, int next) {
  try {
    cut_csv_rows(path, header, next, "generation", "generations");
  } catch (const Error& e) {
    throw EvolveError(e.what());
  }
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
                       const std::optional<std::string>& robot_text,
                       std::string_view start_from_text) const {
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
  if (!start_from_text.empty()) write_file_atomically(start_from_copy(), start_from_text);
}

// Temporaries of a killed session's atomic writes are never complete.
void RunFolder::remove_temporaries() const {
  remove_atomic_temporaries(dir_);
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
