#include "physics/settings.h"

#include <algorithm>
#include <cmath>

#include "robots/limits.h"
#include "util/format.h"

namespace gaitlab {

void EngineOptions::set(Setting option) {
  const auto at =
      std::lower_bound(options_.begin(), options_.end(), option.key,
                       [](const Setting& s, const std::string& key) { return s.key < key; });
  if (at != options_.end() && at->key == option.key) {
    *at = std::move(option);
  } else {
    options_.insert(at, std::move(option));
  }
}

std::vector<Setting> EngineOptions::of(std::string_view engine) const {
  std::vector<Setting> out;
  const std::string prefix = std::string(engine) + ".";
  for (const Setting& s : options_) {
    if (s.key.starts_with(prefix)) out.push_back({s.key.substr(prefix.size()), s.value, s.where});
  }
  return out;
}

namespace {

Schema<WorldSettings> make_world_schema() {
  using W = WorldSettings;
  Schema<W> s("world");
  FieldSpec gravity = spec("gravity", FieldKind::kRealArray, "[gx, gy], m/s^2");
  gravity.min_size = gravity.max_size = 2;
  gravity.range = Range::between(-kMaxGravity, kMaxGravity);
  s.field(
      gravity,
      [](const W& w) {
        return Value{ValueList{{w.gravity.x}, {w.gravity.y}}};
      },
      [](W& w, const Value& v) {
        const auto& l = std::get<ValueList>(v.v);
        w.gravity = {std::get<double>(l[0].v), std::get<double>(l[1].v)};
      });
  s.real("control_dt", &W::control_dt, {0.0, 1.0, true},
         "s, the control period: the controller acts once per control_dt");
  s.integer("substeps", &W::substeps, 1, 10000,
            "physics substeps per control step; the joint springs are re-evaluated at each");
  s.real("ground_height", &W::ground_height,
         Range::between(kGroundHeightBounds.lo, kGroundHeightBounds.hi),
         "m, height of the flat ground");
  s.real("ground_friction", &W::ground_friction, Range::between(0.0, kMaxFriction).with_infinity(),
         "friction coefficient of the ground, mixed with a body's as sqrt(a b)");
  s.real("ground_restitution", &W::ground_restitution, Range::between(0.0, 1.0),
         "restitution of the ground, mixed with a body's as max(a, b)");
  s.real("restitution_threshold", &W::restitution_threshold,
         Range::between(kSpeedThresholdBounds.lo, kSpeedThresholdBounds.hi),
         "m/s, a contact approaching slower than this does not bounce");
  s.real("spring_damping", &W::spring_damping, Range::between(kDampingBounds.lo, kDampingBounds.hi),
         "N m s/rad, damping c of the joint springs k (r - a) - c w");
  s.real("slab_depth", &W::slab_depth, Range::between(kSlabDepthBounds.lo, kSlabDepthBounds.hi),
         "m, depth along z of the bodies' shapes in the 3D engines");
  s.field(
      spec("anchoring", FieldKind::kFlag, "hold a foot's horizontal motion while it is down"),
      [](const W& w) { return Value{w.anchoring.enabled}; },
      [](W& w, const Value& v) { w.anchoring.enabled = std::get<bool>(v.v); });
  FieldSpec capture = spec("anchor_capture_distance", FieldKind::kReal,
                           "m, a foot this close to the ground is anchored");
  capture.range = Range::between(kAnchorDistanceBounds.lo, kAnchorDistanceBounds.hi);
  s.field(
      capture, [](const W& w) { return Value{w.anchoring.capture_distance}; },
      [](W& w, const Value& v) { w.anchoring.capture_distance = std::get<double>(v.v); });
  FieldSpec release = spec("anchor_release_distance", FieldKind::kReal,
                           "m, an anchored foot higher than this is released");
  release.range = {0.0, kAnchorDistanceBounds.hi, true};
  s.field(
      release, [](const W& w) { return Value{w.anchoring.release_distance}; },
      [](W& w, const Value& v) { w.anchoring.release_distance = std::get<double>(v.v); });
  FieldSpec release_time =
      spec("anchor_release_time", FieldKind::kReal,
           "s, an anchored foot that bears no load for longer than this is released (inf: never)");
  release_time.range = Range::at_least(0.0).with_infinity();
  s.field(
      release_time, [](const W& w) { return Value{w.anchoring.release_time}; },
      [](W& w, const Value& v) { w.anchoring.release_time = std::get<double>(v.v); });
  FieldSpec max_force = spec("anchor_max_force", FieldKind::kReal,
                             "N, the largest horizontal force an anchor holds (inf: no limit)");
  max_force.range = Range{0.0, kMaxAnchorForce, true}.with_infinity();
  s.field(
      max_force, [](const W& w) { return Value{w.anchoring.max_force}; },
      [](W& w, const Value& v) { w.anchoring.max_force = std::get<double>(v.v); });
  s.rule({"gravity"}, [](const W& w) {
    const double g = std::hypot(w.gravity.x, w.gravity.y);
    return g <= kMaxGravity ? std::string()
                            : "its length " + format_double(g) + " m/s^2 is more than " +
                                  format_double(kMaxGravity) + " m/s^2";
  });
  s.rule({"control_dt", "substeps"}, [](const W& w) {
    const std::string why = out_of_bounds(w.physics_dt(), kPhysicsDtBounds);
    return why.empty() ? why : "control_dt / substeps: " + why;
  });
  const Range bound = Range::positive().with_infinity();
  s.real(
      "explosion_speed", [](W& w) -> double& { return w.explosion.speed; }, bound,
      "m/s: a body moving faster has blown up, and the episode ends (inf: no bound)");
  s.real(
      "explosion_angular_speed", [](W& w) -> double& { return w.explosion.angular_speed; }, bound,
      "rad/s: a body or joint turning faster has blown up, and the episode ends (inf: no bound)");
  s.real(
      "explosion_distance", [](W& w) -> double& { return w.explosion.distance; }, bound,
      "m: a body farther from the origin has blown up, and the episode ends (inf: no bound)");
  s.real(
      "explosion_energy_gain", [](W& w) -> double& { return w.explosion.energy_gain; }, bound,
      "J/kg: a passive scene whose energy rises more has blown up, and the episode ends");
  s.rule({"anchor_release_distance", "anchor_capture_distance"}, [](const W& w) {
    return w.anchoring.release_distance > w.anchoring.capture_distance
               ? std::string()
               : "must be greater than anchor_capture_distance, so that an anchor cannot "
                 "flicker on and off";
  });
  return s;
}

}  // namespace

const Schema<WorldSettings>& world_schema() {
  static const Schema<WorldSettings> schema = make_world_schema();
  return schema;
}

double mix_friction(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return std::numeric_limits<double>::infinity();
  return std::sqrt(a * b);
}

double mix_restitution(double a, double b) {
  return std::max(a, b);
}

}  // namespace gaitlab
