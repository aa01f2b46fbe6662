// FootAnchoring: when to anchor a foot to the ground and when to let it go, decided once,
// here, from the engine-neutral State, for every backend (the seed paper's "future work": a
// joint between the ground and the foot's lowest point that blocks horizontal motion and
// leaves rotation and vertical motion free, an infinite friction that holds even when the
// foot loses contact for an instant). A backend only makes and removes its joint
// (PhysicsBackend::add_anchor / remove_anchor); Simulation runs this once per control step.
//
// The rule, per foot (a body with role left_foot or right_foot), with h the height of the
// foot's lowest point (physics/geometry.h) above the ground at that x, and "loaded" when the
// State's contacts give the foot a normal force > 0:
// - free:     h <= capture_distance and loaded -> anchor at the ground point below the lowest
//   point. The anchor pins the foot's point that is at that ground point now (its "pin").
//   Only a foot that bears on the ground is caught: an anchor stands for infinite friction,
//   and friction holds no foot that is not pressed on the ground. A swing foot that passes
//   a few millimetres above the ground (most gaits' swing feet do) moves on freely.
// - anchored: h > release_distance   -> release (the foot was lifted). release_distance is
//   larger than capture_distance, so a foot resting at about capture height cannot be
//   anchored and released on alternate steps.
//   Unloaded for longer than release_time (the last loaded State is older than that) ->
//   release: the foot was lifted off, or is being dragged forward with no weight on it.
//   The grace time keeps the anchor through the instants of a bounce, when the foot loses
//   contact briefly and comes down again where it was (the "infinite friction that holds
//   even when the foot loses contact for an instant").
//   Otherwise, if the pin has risen more than release_distance above its ground point while
//   the foot is still down (the foot rolled heel to toe, or toe to heel, and now stands on
//   another part of its sole), or has moved more than release_distance sideways (the anchor
//   gave way under a finite max_force, or a soft engine let it stretch), the anchor moves:
//   released, and made again at the new lowest point if that is within capture_distance.
//   Re-anchoring on the pin's lift, not on every change of the lowest point, keeps a flat
//   foot whose lowest point flips between heel and toe on a rounding error from being moved
//   every step (each move would let the foot creep by the joint's residual).
//
// Why once per control step (60 Hz by default) and not per substep: the decision needs body
// poses, which come with the full State read once per control step (the per-substep path
// reads only joint angles, physics/simulation.h); making and destroying engine joints between
// substeps would be costly and, in Box2D, resets warm starting every time; and the controller,
// which sees one State per control step, sees the anchors that State reports. The price is a delay
// of at most one control step (17 ms): a landing foot is held by ordinary friction until the
// next control step, a lifting foot is held horizontally for at most 17 ms more while it
// rises freely.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

struct AnchorChange {
  enum class Kind { kAdd, kRemove };
  // Why: a foot came down (add), was lifted or bore no load for release_time (remove), rolled
  // onto another part of its sole or slid away from its anchor (remove, then add at the new
  // point when it is still down).
  enum class Reason { kCaptured, kLifted, kUnloaded, kRolled, kSlid };
  Kind kind = Kind::kAdd;
  Reason reason = Reason::kCaptured;
  int body = -1;
  Vec2 ground_point;  // for kAdd
};

class FootAnchoring {
 public:
  // The height of the ground surface at x. Flat now; a terrain passes its own.
  using GroundHeight = std::function<double(double x)>;
  static GroundHeight flat_ground(double height);

  // Throws SimulationError if the settings make no sense (negative capture distance, release
  // distance not above it, max_force not > 0). The robot must outlive this object.
  FootAnchoring(const RobotDescription& robot, const AnchoringSettings& settings,
                GroundHeight ground_height_at);

  // Decides from the State at the end of a control step; returns the changes to make, in
  // order (a move is a kRemove then a kAdd). Valid until the next call. Allocates nothing.
  std::span<const AnchorChange> update(const State& state);

  // Forgets every anchor (a new episode).
  void reset();

  std::span<const int> feet() const { return feet_; }
  bool anchored(int body) const;

 private:
  struct Anchor {
    bool active = false;
    Vec2 ground_point;
    Vec2 pin;                // the pinned point, in the foot's frame
    double loaded_at = 0.0;  // s, State::time when the foot last bore a load
  };
  void anchor_at(std::size_t foot, const State& state, Vec2 lowest, AnchorChange::Reason why);
  void release(std::size_t foot, AnchorChange::Reason why);

  const RobotDescription& robot_;
  AnchoringSettings settings_;
  GroundHeight ground_height_at_;
  std::vector<int> feet_;
  std::vector<Anchor> anchors_;  // one per foot
  std::vector<AnchorChange> changes_;
};

}  // namespace gaitlab
