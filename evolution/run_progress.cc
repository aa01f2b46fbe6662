#include "evolution/run_progress.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "util/format.h"

namespace gaitlab {

std::string short_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream o;
  o.precision(4);
  o << std::fixed << v;
  return o.str();
}

void ProgressLine::show(const GenerationRecord& r, double seconds, int genomes,
                        Conditions conditions) {
  const double left = seconds_left(r, seconds);
  std::ostringstream line;
  line << "gen " << r.generation + 1 << "/" << total_ << " " << stage_name(r.stage) << " | best "
       << short_number(r.stats.best) << " median " << short_number(r.stats.median) << " | "
       << std::lround(genomes / std::max(seconds, 1e-9)) << " eval/s";
  if (r.failed > 0) line << " | " << r.failed << " blew up";
  if (conditions.terrain_amplitude > 0.0) {
    line << " | terrain " << short_number(conditions.terrain_amplitude) << " m";
  }
  if (conditions.anchor_force) {
    line << " | anchors ";
    if (std::isinf(*conditions.anchor_force)) {
      line << "firm";
    } else {
      line << std::defaultfloat << std::setprecision(4) << *conditions.anchor_force << " N";
    }
  }
  line << " | left " << format_duration(left);
  line_.show(line.str());
}

void ProgressLine::break_line() {
  line_.end();
}

double ProgressLine::seconds_left(const GenerationRecord& r, double seconds) {
  const bool afresh = !previous_stage_ || r.stage != *previous_stage_;
  per_generation_ = afresh ? seconds : 0.7 * per_generation_ + 0.3 * seconds;
  previous_stage_ = r.stage;
  return per_generation_ * (total_ - r.generation - 1);
}

}  // namespace gaitlab
