// WorldSettings: everything about the world that is not the robot. A plain value, given to a
// backend together with a RobotDescription when an episode is built.
//
// Its one definition is world_schema(): every settable key with its default (the member
// initialisers below), its limits and its documentation. The same keys are read from a robot
// file's [world], an evolution config's [physics] and the command line, by one function
// (apply_world_settings, physics/world.h). What is an engine's own business (Box2D's solver
// iterations, ODE's stepper, Bullet's solver knobs) is not here: each engine's folder defines
// its options (physics/<engine>/<engine>_options.h), set as "ENGINE.KEY" ([world.ode] solver =
// "quickstep", --engine-option ode.solver=quickstep) and carried here in `engine`.
#pragma once

#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "physics/terrain.h"
#include "robots/description.h"
#include "util/schema.h"
#include "util/value.h"

namespace gaitlab {

// Foot anchoring (the seed paper's "future work"): a foot that bears on the ground with its
// lowest point within capture_distance of it is held horizontally by a joint; it is released
// when the foot rises past release_distance (> capture_distance, so it cannot flicker) or has
// borne no load for longer than release_time (physics/foot_anchoring.h).
struct AnchoringSettings {
  bool enabled = false;
  double capture_distance = 0.005;                             // m
  double release_distance = 0.02;                              // m
  double release_time = 0.05;                                  // s, unloaded
  double max_force = std::numeric_limits<double>::infinity();  // N, horizontal
};

// Bounds past which an episode has blown up rather than moved. No real motion reaches them (a
// body that falls 10 km lands at 443 m/s; a humanoid's fastest segment moves at about 10 m/s),
// and an engine past them returns numbers that mean nothing (a Bullet world at 9e8 m/s, a box
// started 5 m under the ground and thrown 953 m up). Passing one ends the episode with a
// SimulationError naming the body and the time (Simulation::step); inf turns a bound off.
struct ExplosionLimits {
  double speed = 1000.0;         // m/s, of a body's centre of mass
  // rad/s (1600 turns a second), of a body (each control step) and of a joint (each substep,
  // where an explicit spring on a body too light for it blows up first)
  double angular_speed = 1.0e4;
  double distance = 1.0e5;       // m, of a body's centre of mass from the world's origin
  // J/kg of the moving bodies' mass: in a passive scene (no spring stiffness, extra torque or
  // external force), how far the mechanical energy may rise above its value when the scene
  // became passive. Such a scene can only lose energy, but for what contacts add pushing a
  // sunk body out: 100 J/kg is a rise of 10 m.
  double energy_gain = 100.0;
};

// Options of the engines, each "ENGINE.KEY" once, checked against that engine's option schema
// when set (apply_world_settings), sorted by key. An engine reads its own when it builds a
// world (engine_options() below); options of other engines are carried along and ignored.
class EngineOptions {
 public:
  // Sets (or replaces) one already checked option.
  void set(Setting option);
  std::span<const Setting> all() const { return options_; }
  bool empty() const { return options_.empty(); }
  // The options of `engine` with the "ENGINE." prefix taken off their keys.
  std::vector<Setting> of(std::string_view engine) const;

 private:
  std::vector<Setting> options_;
};

struct WorldSettings {
  Vec2 gravity{0.0, -9.81};
  double control_dt = 1.0 / 60.0;  // the controller acts at this rate (the paper's 60 Hz)
  int substeps = 8;                // physics substeps per control step (1/480 s by default)
  double ground_height = 0.0;
  // The ground's profile above ground_height (physics/terrain.h); flat by default. Every
  // backend builds these same segments. Not a key of world_schema(): a terrain is a property
  // of an episode, not of a robot or a world file: programs take --terrain-amplitude and
  // --terrain-seed, the evolution config a [terrain] table.
  Terrain terrain;
  double ground_friction = 1.0;     // mixed with each body's friction by mix_friction()
  double ground_restitution = 0.0;  // mixed by mix_restitution()
  // m/s: a contact approaching slower than this does not bounce, whatever its restitution
  // (Box2D's default; each engine applies it with its own mechanism).
  double restitution_threshold = 1.0;
  double spring_damping = 1.0;  // N m s/rad, the joint springs' damping c in k(r-a) - c w
  double slab_depth = 0.2;      // m, depth of the 3D shapes in 3D engines
  AnchoringSettings anchoring;
  ExplosionLimits explosion;
  EngineOptions engine;

  double physics_dt() const { return control_dt / substeps; }
  // The ground surface's height and slope dh/dx at x (ground_height where the terrain is flat).
  double ground_at(double x) const { return ground_height + terrain.height_at(x); }
  double ground_slope_at(double x) const { return terrain.slope_at(x); }
};

// The engine-neutral keys of WorldSettings, with defaults, limits and documentation.
const Schema<WorldSettings>& world_schema();

// An engine's typed options: its schema's defaults with the engine's entries of
// `settings.engine` applied (they were checked when set, so this does not throw).
template <class Options>
Options engine_options(const Schema<Options>& schema, const WorldSettings& settings) {
  Options options;
  schema.apply(options, settings.engine.of(schema.name()), schema.name());
  return options;
}

// The friction coefficient of a contact between two surfaces: the geometric mean, Box2D's
// rule, applied by every backend so that "friction 0.8" means the same thing everywhere.
// Infinite friction on either side gives infinite friction.
double mix_friction(double a, double b);
// Restitution of a contact: the larger of the two (Box2D's rule), in every backend.
double mix_restitution(double a, double b);

}  // namespace gaitlab
