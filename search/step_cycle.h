// The step cycle search of the seed paper's "Future Work": the robot's states searched, with
// the simulator as the successor function, for a sequence of discrete actions (search/
// action_set.h) that completes a step cycle: the feet have changed places (`foot_changes` times
// the front foot changed) and the centre of mass has advanced `advance` metres, with the head
// high all along (a node whose head drops is a dead end). A robot without feet (the wheel) has
// the advance alone as its goal.
//
// Successors: every search node is an action sequence from the start pose. Two ways to make a
// node's world again (`successor`):
//   replay   the sequence replayed in a fresh world (Box2D and Bullet reproduce exactly only
//            from a fresh world, physics/: exact on every engine by construction). The world
//            of the last node made is kept: a node that extends it only steps on (a
//            depth-first search's first child is free; its siblings each replay their parent).
//   restore  the node keeps its bodies' states and time, and a child's world is a fresh world
//            started in them (PhysicsBackend::reset's `initial`, the take-over episodes' way,
//            which every backend implements). One action's steps per node, whatever its depth;
//            but not exact: what the engine carried from step to step (its contacts' warm
//            starts, Box2D's and Bullet's contact caches, the springs' last torques) starts
//            afresh at every node, and a foot change across a node's boundary is not counted
//            (the order of the feet is established anew). A found cycle is always judged by
//            replay (cycle(), replay(), run.h's result).
//
// The heuristic (the paper's: "the least number of simulation steps each body would need to
// reach a goal position at a maximum speed or acceleration"): the least number of actions in
// which the centre of mass, starting at its present speed v, could cover the distance left to
// the goal with its speed at most max_speed and its acceleration at most max_acceleration; at
// least 1 for a node that is not a goal. Admissible as long as those bounds hold for the
// robot's centre of mass (the config states them; a walk of the humanoid is far slower than
// the default 3 m/s).
//
// Duplicates: a node's key is its world quantized (every body's x, y, angle, velocities, to
// the [duplicates] quanta) with its foot changes; nodes of equal keys count as one state (see
// search/graph_search.h for what that costs). Without duplicate detection the key is the
// action sequence itself.
//
// Mirrored: the search looks for half a cycle (half the foot changes, rounded up, and half the
// advance); the cycle is that half followed by its mirror image (each action with left and
// right swapped).
//
// The goal test: a node that reaches the search's goal (the half, when mirrored) is a goal when
// its cycle, replayed `repeats` times in a row from the start pose, reaches the whole goal each
// time with the head high throughout (checked by replay when mirrored or repeats > 1, once per
// node). The heuristic is 0 at any node that reaches the search's goal.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "control/episode.h"
#include "search/action_set.h"
#include "search/graph_search.h"

namespace gaitlab {

struct CycleGoal {
  double advance = 0.3;               // m, of the centre of mass
  int foot_changes = 2;               // of the front foot (2: each foot stepped once)
  double head_height_fraction = 0.9;  // the head above this of its start height throughout
  // The cycle must be walked this many times in a row from the start pose (each time its
  // advance and foot changes, the head high throughout): 1 is the cycle alone; more rules out
  // a lunge that ends in a fall.
  int repeats = 1;
};

struct CycleHeuristic {
  double max_speed = 3.0;  // m/s, a bound on the centre of mass's speed
  double max_acceleration = std::numeric_limits<double>::infinity();  // m/s^2
};

struct DuplicateQuanta {
  bool enabled = true;
  double position = 0.02;      // m
  double angle = 0.05;         // rad
  double speed = 0.1;          // m/s
  double angular_speed = 0.5;  // rad/s
};

enum class WorldRemake { kReplay, kRestore };

struct StepCycleConfig {
  WorldRemake successor = WorldRemake::kReplay;
  ActionSetConfig actions;
  bool mirrored = false;
  CycleGoal goal;
  CycleHeuristic heuristic;
  DuplicateQuanta duplicates;
  EpisodeSettings episode;  // its stride sets the start pose; noise must be 0
};

struct CycleNode {
  std::vector<std::uint16_t> actions;  // from the start pose
  double advance = 0.0;                // m, of the centre of mass since the start
  double com_vx = 0.0;                 // m/s, over the last control step
  int foot_changes = 0;
  bool dead = false;  // the head dropped or the world failed: no successors
  std::uint64_t key = 0;
  // WorldRemake::kRestore: the world after the node's last action, and the centre of mass's x
  // at the start pose (advance is measured from it).
  std::vector<BodyState> bodies;
  double time = 0.0;
  double start_x = 0.0;
  bool head_low = false;
};

// What a whole action sequence does, replayed from the start pose.
struct CycleOutcome {
  double advance = 0.0;  // m, of the centre of mass
  int foot_changes = 0;
  bool head_high = true;  // all along
  bool failed = false;    // a SimulationError
  double seconds = 0.0;   // simulated
  int control_steps = 0;
};

// What the search reads of an episode: the centre of mass's advance since the start and its
// speed over the last control step, the foot changes, whether (and for how long) the head
// stayed high.
class CycleMeter final : public EpisodeObserver {
 public:
  explicit CycleMeter(double control_dt) : dt_(control_dt) {}
  void begin(const State& initial, const StepTerms& terms) override;
  bool observe(const EpisodeStep& step) override;
  double advance() const { return advance_; }
  double com_vx() const { return com_vx_; }
  int changes() const { return changes_; }
  bool head_low() const { return head_low_; }
  double head_high_s() const { return head_high_steps_ * dt_; }
  // After begin(): goes on from a restored node's measures (WorldRemake::kRestore).
  void resume(double start_x, int changes, bool head_low);
  double start_x() const { return start_x_; }

 private:
  double dt_;
  double start_x_ = 0.0, advance_ = 0.0, com_vx_ = 0.0;
  int changes_ = 0;
  int head_high_steps_ = 0;
  bool head_low_ = false;
};

class StepCycleProblem {
 public:
  using Node = CycleNode;

  // Throws SearchError for a config the robot cannot take (foot changes without feet, a head
  // height without a head, noise in the episode) and what ActionSet throws.
  StepCycleProblem(const RobotDescription& robot, const std::string& backend,
                   const WorldSettings& world, const StepCycleConfig& config);
  ~StepCycleProblem();

  Node root();
  void expand(const Node& node, std::vector<Successor<Node>>& out);
  double heuristic(const Node& node) const;
  bool is_goal(const Node& node);
  std::uint64_t key(const Node& node) const { return node.key; }

  const ActionSet& actions() const { return actions_; }
  int hold_steps() const { return hold_; }
  double control_dt() const { return world_.control_dt; }
  // The goal this search looks for: the config's, halved when mirrored.
  const CycleGoal& search_goal() const { return goal_; }

  // The cycle a found path stands for: its actions, followed by their mirror when mirrored.
  std::vector<std::uint16_t> cycle(const Node& goal) const;
  // That cycle `repeats` times in a row: what the goal test walks.
  std::vector<std::uint16_t> walk(const Node& goal) const;
  // Replays `actions` from the start pose in a fresh world; `each_step`, when given, is called
  // before each control step with the State the actions see and the action held.
  CycleOutcome replay(const std::vector<std::uint16_t>& actions,
                      const std::function<void(const State&, int action)>& each_step = {});

  // The world after the last node made or the last replay.
  const State& state() const { return episode_.simulation().state(); }

  // Simulation work so far: fresh worlds begun, control steps simulated.
  std::int64_t worlds_begun() const { return worlds_; }
  std::int64_t control_steps() const { return steps_; }
  // Nodes that reached the search's goal and had their cycle replayed (mirrored or repeats > 1),
  // and how many of those cycles held.
  std::int64_t cycles_checked() const { return static_cast<std::int64_t>(verified_.size()); }
  std::int64_t cycles_held() const;

 private:
  class Script;
  // Makes the live world that of `actions` (stepping on, or replaying from a fresh world).
  void reach(const std::vector<std::uint16_t>& actions);
  // WorldRemake::kRestore: a fresh world started in the node's bodies (the root's: the start pose).
  void restore(const Node& node);
  void begin_world();
  // Runs one action in the live world; false when the world failed.
  bool run_action(int action);
  Node node_of(std::vector<std::uint16_t> actions) const;
  // World and measures from `start` (replay) or `node` (restore).
  void begin_world(const EpisodeStart& start);
  std::uint64_t quantized_key() const;
  // The node reaches the search's goal (the half cycle's when mirrored).
  bool reaches_search_goal(const Node& node) const;
  // Its cycle, repeated, reaches the whole goal every time (by replay, remembered per node).
  bool cycle_holds(const Node& node);

  const RobotDescription& robot_;
  WorldSettings world_;
  StepCycleConfig config_;
  CycleGoal goal_;
  ActionSet actions_;
  int hold_ = 1;
  std::unique_ptr<Script> script_;
  std::unique_ptr<CycleMeter> tracker_;
  Episode episode_;
  std::vector<std::uint16_t> live_;                   // the actions the live world has run
  bool live_ok_ = false;                              // the live world exists and has not failed
  std::unordered_map<std::uint64_t, bool> verified_;  // cycle_holds, by the actions' hash
  std::int64_t worlds_ = 0;
  std::int64_t steps_ = 0;
};

}  // namespace gaitlab
