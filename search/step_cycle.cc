#include "search/step_cycle.h"

#include <algorithm>
#include <cmath>

#include "control/actuation.h"
#include "physics/registry.h"
#include "search/error.h"
#include "util/hash.h"

namespace gaitlab {

// Holds one action's springs at every control step.
class StepCycleProblem::Script final : public Policy {
 public:
  Script(const RobotDescription& robot, const ActionSet& actions)
      : robot_(robot), actions_(actions) {}
  void hold(int action) { action_ = action; }
  int held() const { return action_; }
  void on_step(std::function<void(const State&, int)> f) { each_step_ = std::move(f); }

  int feature_count() const override { return 0; }
  void set_ground(const WorldSettings&) override {}
  void act(const State& seen, std::span<SpringCommand> springs, std::span<const double>) override {
    if (each_step_) each_step_(seen, action_);
    outputs_to_springs(actions_.outputs(action_), robot_, springs);
  }

 private:
  const RobotDescription& robot_;
  const ActionSet& actions_;
  int action_ = 0;
  std::function<void(const State&, int)> each_step_;
};

void CycleMeter::begin(const State&, const StepTerms& terms) {
  start_x_ = terms.com_x;
  advance_ = com_vx_ = 0.0;
  changes_ = head_high_steps_ = 0;
  head_low_ = false;
}

void CycleMeter::resume(double start_x, int changes, bool head_low) {
  start_x_ = start_x;
  changes_ = changes;
  head_low_ = head_low;
}

bool CycleMeter::observe(const EpisodeStep& step) {
  if (step.terms.foot_changed) ++changes_;
  head_low_ = head_low_ || step.terms.head_low;
  if (!step.terms.head_low) ++head_high_steps_;
  advance_ = step.terms.com_x - start_x_;
  com_vx_ = step.terms.com_dx / dt_;
  return true;
}

namespace {

StepTermsConfig terms_config(const StepCycleConfig& c) {
  StepTermsConfig t;
  t.head_height_fraction = c.goal.head_height_fraction;
  return t;
}

CycleGoal halved(const CycleGoal& goal, bool mirrored) {
  CycleGoal g = goal;
  if (mirrored) {
    g.advance = goal.advance / 2.0;
    g.foot_changes = (goal.foot_changes + 1) / 2;
  }
  return g;
}

}  // namespace

StepCycleProblem::StepCycleProblem(const RobotDescription& robot, const std::string& backend,
                                   const WorldSettings& world, const StepCycleConfig& config)
    : robot_(robot),
      world_(world),
      config_(config),
      goal_(halved(config.goal, config.mirrored)),
      actions_(robot, config.actions),
      hold_(std::max(1, static_cast<int>(std::lround(config.actions.hold / world.control_dt)))),
      script_(std::make_unique<Script>(robot, actions_)),
      tracker_(std::make_unique<CycleMeter>(world.control_dt)),
      episode_(robot, make_backend(backend), terms_config(config)) {
  const bool feet = robot.body_with_role(BodyRole::kLeftFoot) >= 0 &&
                    robot.body_with_role(BodyRole::kRightFoot) >= 0;
  if (config.goal.foot_changes > 0 && !feet) {
    throw SearchError("goal: foot_changes = " + std::to_string(config.goal.foot_changes) +
                      ", but robot '" + robot.name +
                      "' has no left_foot and right_foot bodies (set foot_changes = 0)");
  }
  const EpisodeSettings& e = config.episode;
  if (e.state_noise > 0.0 || e.feature_noise > 0.0 || e.torque_noise > 0.0 || e.pose_noise > 0.0) {
    throw SearchError(
        "episode: the search's successor function must be deterministic: "
        "state_noise, feature_noise, torque_noise and pose_noise must be 0");
  }
  if (config.mirrored) {
    for (int a = 0; a < actions_.size(); ++a) {
      if (actions_.mirror(a) < 0) {
        throw SearchError("mirrored: action '" + actions_.name(a) +
                          "' has no mirror image among the actions");
      }
    }
  }
  // Long enough for any search: the episode's own end never comes first.
  config_.episode.seconds = 1e5;
}

StepCycleProblem::~StepCycleProblem() = default;

void StepCycleProblem::begin_world() {
  begin_world(EpisodeStart{});
}

void StepCycleProblem::begin_world(const EpisodeStart& start) {
  ++worlds_;
  live_.clear();
  EpisodeObserver* observers[] = {tracker_.get()};
  live_ok_ = episode_.begin(script_.get(), world_, config_.episode, 0, observers, start);
}

void StepCycleProblem::restore(const Node& node) {
  if (node.actions.empty()) {
    begin_world();
    return;
  }
  begin_world(EpisodeStart{node.bodies, node.time});
  tracker_->resume(node.start_x, node.foot_changes, node.head_low);
  live_ = node.actions;
}

bool StepCycleProblem::run_action(int action) {
  script_->hold(action);
  for (int k = 0; k < hold_ && live_ok_; ++k) {
    ++steps_;
    live_ok_ = episode_.advance();
  }
  live_.push_back(static_cast<std::uint16_t>(action));
  return live_ok_;
}

void StepCycleProblem::reach(const std::vector<std::uint16_t>& actions) {
  const bool extends = live_ok_ && live_.size() <= actions.size() &&
                       std::equal(live_.begin(), live_.end(), actions.begin());
  if (!extends) begin_world();
  for (std::size_t i = live_.size(); i < actions.size() && live_ok_; ++i) run_action(actions[i]);
}

std::uint64_t StepCycleProblem::quantized_key() const {
  const DuplicateQuanta& q = config_.duplicates;
  Fnv1a h;
  const auto put = [&h](double v, double quantum) {
    h.i64(static_cast<std::int64_t>(std::floor(v / quantum)));
  };
  for (const BodyState& b : episode_.simulation().state().bodies) {
    put(b.x, q.position);
    put(b.y, q.position);
    put(b.angle, q.angle);
    put(b.vx, q.speed);
    put(b.vy, q.speed);
    put(b.omega, q.angular_speed);
  }
  h.i64(tracker_->changes());
  return h.value();
}

StepCycleProblem::Node StepCycleProblem::node_of(std::vector<std::uint16_t> actions) const {
  Node n;
  n.actions = std::move(actions);
  n.dead = !live_ok_ || tracker_->head_low();
  n.advance = tracker_->advance();
  n.com_vx = tracker_->com_vx();
  n.foot_changes = tracker_->changes();
  n.head_low = tracker_->head_low();
  if (config_.successor == WorldRemake::kRestore && live_ok_) {
    n.bodies = episode_.simulation().state().bodies;
    n.time = episode_.simulation().state().time;
    n.start_x = tracker_->start_x();
  }
  if (config_.duplicates.enabled && live_ok_) {
    n.key = quantized_key();
  } else {
    Fnv1a h;
    h.str(n.dead ? "dead" : "path");
    for (std::uint16_t a : n.actions) h.u64(a);
    n.key = h.value();
  }
  return n;
}

StepCycleProblem::Node StepCycleProblem::root() {
  begin_world();
  return node_of({});
}

void StepCycleProblem::expand(const Node& node, std::vector<Successor<Node>>& out) {
  out.clear();
  if (node.dead) return;
  for (int a = 0; a < actions_.size(); ++a) {
    if (config_.successor == WorldRemake::kRestore) {
      restore(node);
    } else {
      reach(node.actions);
    }
    run_action(a);
    out.push_back({node_of(live_), 1.0});
  }
}

bool StepCycleProblem::reaches_search_goal(const Node& node) const {
  return !node.dead && node.advance >= goal_.advance && node.foot_changes >= goal_.foot_changes;
}

bool StepCycleProblem::cycle_holds(const Node& node) {
  if (!config_.mirrored && config_.goal.repeats == 1) return true;  // the node is its cycle
  Fnv1a h;
  for (std::uint16_t a : node.actions) h.u64(a);
  const auto known = verified_.find(h.value());
  if (known != verified_.end()) return known->second;
  const std::size_t cycle_actions = cycle(node).size();
  // Each repeat's advance and foot changes, read where the next begins and at the end.
  const int period = static_cast<int>(cycle_actions) * hold_;
  bool holds = true;
  int k = 0;
  double before = 0.0;
  int changes_before = 0;
  const auto check = [&](double advance, int changes) {
    holds = holds && advance - before >= config_.goal.advance &&
            changes - changes_before >= config_.goal.foot_changes;
    before = advance;
    changes_before = changes;
  };
  const CycleOutcome o = replay(walk(node), [&](const State&, int) {
    if (k > 0 && k % period == 0) check(tracker_->advance(), tracker_->changes());
    ++k;
  });
  check(o.advance, o.foot_changes);
  holds = holds && !o.failed && o.head_high;
  verified_[h.value()] = holds;
  return holds;
}

std::int64_t StepCycleProblem::cycles_held() const {
  return std::count_if(verified_.begin(), verified_.end(), [](const auto& v) { return v.second; });
}

bool StepCycleProblem::is_goal(const Node& node) {
  return reaches_search_goal(node) && cycle_holds(node);
}

double StepCycleProblem::heuristic(const Node& node) const {
  if (reaches_search_goal(node)) return 0.0;
  const double distance = std::max(0.0, goal_.advance - node.advance);
  const double v_max = std::max(config_.heuristic.max_speed, node.com_vx);
  const double a = config_.heuristic.max_acceleration;
  double t;  // the least time to cover `distance` from speed v
  const double v = node.com_vx;
  if (!std::isfinite(a) || v >= v_max) {
    t = distance / v_max;
  } else {
    const double t_up = (v_max - v) / a;           // to reach the top speed
    const double d_up = (v + v_max) / 2.0 * t_up;  // covered meanwhile
    t = d_up >= distance ? (-v + std::sqrt(v * v + 2.0 * a * distance)) / a
                         : t_up + (distance - d_up) / v_max;
  }
  const double action_seconds = hold_ * world_.control_dt;
  return std::max(1.0, std::ceil(t / action_seconds - 1e-9));
}

std::vector<std::uint16_t> StepCycleProblem::cycle(const Node& goal) const {
  std::vector<std::uint16_t> c = goal.actions;
  if (config_.mirrored) {
    for (std::uint16_t a : goal.actions)
      c.push_back(static_cast<std::uint16_t>(actions_.mirror(a)));
  }
  return c;
}

std::vector<std::uint16_t> StepCycleProblem::walk(const Node& goal) const {
  const std::vector<std::uint16_t> one = cycle(goal);
  std::vector<std::uint16_t> w;
  for (int r = 0; r < config_.goal.repeats; ++r) w.insert(w.end(), one.begin(), one.end());
  return w;
}

CycleOutcome StepCycleProblem::replay(const std::vector<std::uint16_t>& actions,
                                      const std::function<void(const State&, int)>& each_step) {
  script_->on_step(each_step);
  begin_world();
  for (std::uint16_t a : actions) {
    if (!run_action(a)) break;
  }
  script_->on_step({});
  CycleOutcome o;
  o.advance = tracker_->advance();
  o.foot_changes = tracker_->changes();
  o.head_high = !tracker_->head_low();
  o.failed = !live_ok_;
  o.control_steps = episode_.outcome().steps;
  o.seconds = o.control_steps * world_.control_dt;
  live_ok_ = false;  // the live world ran with a step hook: let the search begin afresh
  return o;
}

}  // namespace gaitlab
