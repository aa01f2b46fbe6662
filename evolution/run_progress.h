// The progress line of a run (part of run_evolve): one line per generation with its stage, best
// and median fitness, evaluations per second, blow-ups, terrain and the time left; on a
// terminal one line rewritten in place with '\r', otherwise plain lines (for a log file).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "evolution/run_folder.h"
#include "util/live_line.h"

namespace gaitlab {

// A number as the progress line shows it: 4 decimals ("inf", "-inf", "nan" as such).
std::string short_number(double v);

class ProgressLine {
 public:
  ProgressLine(std::ostream& out, bool live, int total) : line_(out, live), total_(total) {}

  // What the generation's episodes ran on, when it changes with the generations: ground of
  // `terrain_amplitude` metres (0: flat), anchors that hold at most `anchor_force` newtons
  // (shown only with an anchor_force_schedule).
  struct Conditions {
    double terrain_amplitude = 0.0;
    std::optional<double> anchor_force;
  };
  // Generation `record` is done: it took `seconds` to score `genomes` genomes (the pool and its
  // median genome) in `conditions`.
  void show(const GenerationRecord& record, double seconds, int genomes, Conditions conditions);

  // Ends a live line, so that what is printed next starts on a line of its own.
  void break_line();

 private:
  double seconds_left(const GenerationRecord& record, double seconds);

  LiveLine line_;
  int total_;
  // Time left from a moving average of recent generations (the stand stage's generations end
  // early and are much cheaper than the walk stage's, so a new stage starts it afresh).
  double per_generation_ = 0.0;
  std::optional<Stage> previous_stage_;
};

}  // namespace gaitlab
