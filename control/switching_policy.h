// Several policies taking turns in one episode: the seed paper's "ultimate goal", a user
// handing control from a walk controller to a jump controller and back at any moment. Which
// policy acts is chosen by a schedule of control steps (simulate --switch) or live, between
// control steps (play).
//
// The policies share the episode's clock: a network with a clock ([network] clock_period) sees
// the episode's time whoever acted before, so a walk's rhythm goes on through a jump, and a
// take-over episode starts at the recorded state's own time (control/take_over.h) so that
// training meets the phases that switching in will. (Measured: a walker handed control from
// itself with its clock restarted at the hand-over falls in 8 of 10 moments on Box2D.)
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "control/episode.h"

namespace gaitlab {

struct NamedPolicy {
  std::string name;
  std::unique_ptr<Policy> policy;
};

// From control step `step` (0 = the first) on, policy `policy` (an index) acts.
struct PolicySwitch {
  int step = 0;
  int policy = 0;
};

class SwitchingPolicy final : public Policy {
 public:
  // At least one policy, names unique; the first acts until a switch says otherwise. Throws
  // std::invalid_argument otherwise.
  explicit SwitchingPolicy(std::vector<NamedPolicy> policies);

  // The hand-overs of every episode, by control step (ascending, policies in range; throws
  // std::invalid_argument naming the problem otherwise). Replaces any schedule before.
  void set_schedule(std::vector<PolicySwitch> schedule);
  // Hands control to policy `index` from the next control step on (live use); the schedule
  // still applies at its steps.
  void select(int index);

  int active() const { return active_; }
  int size() const { return static_cast<int>(policies_.size()); }
  const std::string& name(int index) const;
  // The index of the policy called `name`, or -1.
  int find(std::string_view name) const;

  int feature_count() const override;
  // Every policy's ground; and the episode begins: the control step count restarts, the first
  // policy (or the schedule's at step 0) takes control.
  void set_ground(const WorldSettings& settings) override;
  void act(const State& seen, std::span<SpringCommand> springs,
           std::span<const double> feature_noise) override;

 private:
  std::vector<NamedPolicy> policies_;
  std::vector<PolicySwitch> schedule_;
  std::size_t next_switch_ = 0;  // the schedule's first entry not yet applied
  int step_ = 0;                 // the control step act() is called for
  int active_ = 0;
  int pending_ = -1;  // select()'s choice, applied at the next act()
};

// "NAME=FILE" split at its first '=' when NAME is a word (letters, digits, '_', '-', starting
// with a letter); anything else is a file with no name, returned as {"", text}.
std::pair<std::string, std::string> split_named_file(const std::string& text);

// The controller files `given` (each "NAME=FILE", or one plain FILE, named after its file:
// x.controller.toml is "x") loaded for `robot` (make_policy, load_controller's one-line errors).
// Throws std::invalid_argument for a plain FILE among several, or two of one name.
std::unique_ptr<SwitchingPolicy> load_named_policies(const std::vector<std::string>& given,
                                                     const RobotDescription& robot);

// "T:NAME,T:NAME,..." (T in seconds, ascending from 0) as control steps of `control_dt` (the
// nearest), NAME looked up in `policies`; throws std::invalid_argument naming the entry that
// is wrong: a time that is not a number, not ascending or two at one control step, a name
// that is not a controller.
std::vector<PolicySwitch> parse_switches(const std::string& text, double control_dt,
                                         const SwitchingPolicy& policies);

}  // namespace gaitlab
