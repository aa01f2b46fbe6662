#include "physics/foot_anchoring.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "physics/error.h"
#include "physics/geometry.h"
#include "util/format.h"

namespace gaitlab {

FootAnchoring::GroundHeight FootAnchoring::flat_ground(double height) {
  return [height](double) { return height; };
}

FootAnchoring::FootAnchoring(const RobotDescription& robot, const AnchoringSettings& settings,
                             GroundHeight ground_height_at)
    : robot_(robot), settings_(settings), ground_height_at_(std::move(ground_height_at)) {
  const AnchoringSettings& s = settings_;
  if (!(s.capture_distance >= 0.0) || !std::isfinite(s.capture_distance)) {
    throw SimulationError("foot anchoring: capture_distance must be a finite distance >= 0, not " +
                          format_double(s.capture_distance));
  }
  if (!(s.release_distance > s.capture_distance) || !std::isfinite(s.release_distance)) {
    throw SimulationError("foot anchoring: release_distance (" + format_double(s.release_distance) +
                          ") must be finite and larger than capture_distance (" +
                          format_double(s.capture_distance) + ")");
  }
  if (!(s.release_time >= 0.0)) {
    throw SimulationError("foot anchoring: release_time must be >= 0 (infinite: never), not " +
                          format_double(s.release_time));
  }
  if (!(s.max_force > 0.0)) {
    throw SimulationError("foot anchoring: max_force must be > 0 (infinite: no limit), not " +
                          format_double(s.max_force));
  }
  if (!ground_height_at_) ground_height_at_ = flat_ground(0.0);
  for (BodyRole role : {BodyRole::kLeftFoot, BodyRole::kRightFoot}) {
    for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
      const BodyDesc& body = robot.bodies[b];
      const int index = static_cast<int>(b);
      if (body.role == role && !body.fixed &&
          std::find(feet_.begin(), feet_.end(), index) == feet_.end()) {
        feet_.push_back(index);
      }
    }
  }
  anchors_.assign(feet_.size(), Anchor{});
  changes_.reserve(2 * feet_.size());
}

void FootAnchoring::reset() {
  std::fill(anchors_.begin(), anchors_.end(), Anchor{});
}

bool FootAnchoring::anchored(int body) const {
  for (std::size_t f = 0; f < feet_.size(); ++f) {
    if (feet_[f] == body) return anchors_[f].active;
  }
  return false;
}

void FootAnchoring::anchor_at(std::size_t foot, const State& state, Vec2 lowest,
                              AnchorChange::Reason why) {
  const int body = feet_[foot];
  const BodyState& pose = state.bodies[body];
  const Vec2 ground{lowest.x, ground_height_at_(lowest.x)};
  Anchor& a = anchors_[foot];
  a.active = true;
  a.ground_point = ground;
  a.pin = to_local(ground, {pose.x, pose.y}, pose.angle);
  a.loaded_at = state.time;
  changes_.push_back({AnchorChange::Kind::kAdd, why, body, ground});
}

void FootAnchoring::release(std::size_t foot, AnchorChange::Reason why) {
  anchors_[foot].active = false;
  changes_.push_back({AnchorChange::Kind::kRemove, why, feet_[foot], {}});
}

std::span<const AnchorChange> FootAnchoring::update(const State& state) {
  changes_.clear();
  for (std::size_t f = 0; f < feet_.size(); ++f) {
    const int body = feet_[f];
    const BodyState& pose = state.bodies[body];
    const Vec2 lowest = lowest_point(robot_.bodies[body], pose);
    const double h = lowest.y - ground_height_at_(lowest.x);
    const bool loaded = state.normal_force(body) > 0.0;
    const bool down = h <= settings_.capture_distance && loaded;
    Anchor& a = anchors_[f];
    if (!a.active) {
      if (down) anchor_at(f, state, lowest, AnchorChange::Reason::kCaptured);
      continue;
    }
    if (loaded) a.loaded_at = state.time;
    if (h > settings_.release_distance) {
      release(f, AnchorChange::Reason::kLifted);
      continue;
    }
    if (state.time - a.loaded_at > settings_.release_time) {
      release(f, AnchorChange::Reason::kUnloaded);
      continue;
    }
    const Vec2 pin = to_world(a.pin, {pose.x, pose.y}, pose.angle);
    const bool rolled = pin.y - a.ground_point.y > settings_.release_distance;
    const bool slid = std::abs(pin.x - a.ground_point.x) > settings_.release_distance;
    if (!rolled && !slid) continue;
    const auto why = rolled ? AnchorChange::Reason::kRolled : AnchorChange::Reason::kSlid;
    release(f, why);
    if (down) anchor_at(f, state, lowest, why);
  }
  return changes_;
}

}  // namespace gaitlab
