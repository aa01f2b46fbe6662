// What an engine says about itself (ODE's dMessage warnings, Bullet's reportErrorWarning,
// MuJoCo's mju_user_warning) goes through the project, never raw to the terminal: an engine
// writing on stdout in front of `simulate --json`'s object makes the JSON unreadable, and a line
// on stderr that nothing counts is a result nobody can trust. Each backend installs its engine's
// handlers once per process, and they call report_engine_message,
// which counts the message in the log of the backend that is stepping on this thread
// (PhysicsBackend sets it around every call into its engine), so parallel episodes on other
// threads keep their own counts. Messages that mean the step's result is wrong (ODE's dError
// and dDebug, which abort the process once their handler returns; MuJoCo's mju_error) are not
// reported here: their handlers throw SimulationError instead.
#pragma once

#include <string>
#include <string_view>

namespace gaitlab {

// The messages of one episode: how many, and the first one's text (escaped and cut to a
// readable length), for reports.
struct EngineMessages {
  int count = 0;
  std::string first;
};

// Counts `text` (from engine `engine`) in the log of the backend stepping on this thread; with
// none (a message outside any episode, e.g. while an engine initialises), drops it. Allocates
// only for the first message of an episode.
void report_engine_message(std::string_view engine, std::string_view text);

// While alive, report_engine_message on this thread counts into `log`; nests (the previous log
// comes back at the end of the scope).
class EngineMessageScope {
 public:
  explicit EngineMessageScope(EngineMessages& log);
  ~EngineMessageScope();
  EngineMessageScope(const EngineMessageScope&) = delete;
  EngineMessageScope& operator=(const EngineMessageScope&) = delete;

 private:
  EngineMessages* previous_;
};

// A message's text made fit for one line of a report: control characters (an engine's own
// newlines among them) as spaces, runs of spaces as one, at most kMessageChars characters.
std::string one_line_message(std::string_view engine, std::string_view text);
inline constexpr std::size_t kMessageChars = 200;

}  // namespace gaitlab
