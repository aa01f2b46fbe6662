// A program's progress line: on a terminal one line rewritten in place ('\r', then the rest of
// the old line cleared), otherwise a plain line each time (for a log file or a pipe). What
// evolve, learn and search show their progress with.
#pragma once

#include <ostream>
#include <string_view>

namespace gaitlab {

class LiveLine {
 public:
  LiveLine(std::ostream& out, bool live) : out_(out), live_(live) {}
  void show(std::string_view line) {
    if (live_) {
      out_ << '\r' << line << "\x1b[K" << std::flush;
    } else {
      out_ << line << '\n' << std::flush;
    }
  }
  // Ends a line rewritten in place, so that what is printed next starts on a line of its own.
  void end() {
    if (live_) out_ << '\n' << std::flush;
  }
  bool live() const { return live_; }

 private:
  std::ostream& out_;
  bool live_;
};

}  // namespace gaitlab
