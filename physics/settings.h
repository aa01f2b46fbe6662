// WorldSettings: everything about the world that is not the robot. A plain value, given to a
// backend together with a RobotDescription when an episode is built.
#pragma once

#include <limits>

#include "physics/terrain.h"
#include "robots/description.h"

namespace gaitlab {

// Foot anchoring (the seed paper's "future work"): while a foot's lowest point is within
// capture_distance of the ground a joint blocks its horizontal motion; it is released when the
// foot rises past release_distance (> capture_distance, so it cannot flicker).
struct AnchoringSettings {
  bool enabled = false;
  double capture_distance = 0.005;                             // m
  double release_distance = 0.02;                              // m
  double max_force = std::numeric_limits<double>::infinity();  // N, horizontal
};

// ODE's solver choice; other engines ignore it.
enum class OdeStepper { kWorldStep, kQuickStep };

struct WorldSettings {
  Vec2 gravity{0.0, -9.81};
  double control_dt = 1.0 / 60.0;  // the controller acts at this rate (the paper's 60 Hz)
  int substeps = 8;                // physics substeps per control step (1/480 s by default)
  double ground_height = 0.0;
  // The ground's profile above ground_height (physics/terrain.h); flat by default. Every
  // backend builds these same segments; a robot file's [world] cannot set it (a terrain is a
  // property of an episode, not of a robot): programs take --terrain-amplitude and
  // --terrain-seed, the evolution config a [terrain] table.
  Terrain terrain;
  double ground_friction = 1.0;     // mixed with each body's friction by mix_friction()
  double ground_restitution = 0.0;  // mixed by mix_restitution()
  double spring_damping = 1.0;      // N m s/rad, the joint springs' damping c in k(r-a) - c w
  double slab_depth = 0.2;          // m, depth of the 3D shapes in 3D engines
  int velocity_iterations = 8;      // Box2D
  int position_iterations = 3;      // Box2D
  OdeStepper ode_stepper = OdeStepper::kWorldStep;
  int ode_quickstep_iterations = 20;
  // ODE's soft contact: error reduction (the share of the penetration removed per step) and
  // constraint force mixing (softness); together a spring of ERP / (dt CFM) N/m and a damper of
  // (1 - ERP) / CFM N s/m per contact point (9.6e6 N/m and 8e4 N s/m at 1/480 s).
  double ode_contact_erp = 0.2;
  double ode_contact_cfm = 1e-5;
  double ode_surface_layer = 1e-4;  // m, penetration ODE leaves before pushing out (no jitter)
  // m/s: a contact approaching slower than this does not bounce, whatever its restitution
  // (Box2D's default; each engine applies it with its own mechanism).
  double restitution_threshold = 1.0;
  AnchoringSettings anchoring;

  double physics_dt() const { return control_dt / substeps; }
  // The ground surface's height and slope dh/dx at x (ground_height where the terrain is flat).
  double ground_at(double x) const { return ground_height + terrain.height_at(x); }
  double ground_slope_at(double x) const { return terrain.slope_at(x); }
};

// The friction coefficient of a contact between two surfaces: the geometric mean, Box2D's
// rule, applied by every backend so that "friction 0.8" means the same thing everywhere.
// Infinite friction on either side gives infinite friction.
double mix_friction(double a, double b);
// Restitution of a contact: the larger of the two (Box2D's rule), in every backend.
double mix_restitution(double a, double b);

// Applies the world defaults a robot file may carry over `settings`.
WorldSettings with_defaults(WorldSettings settings, const WorldDefaults& defaults);

}  // namespace gaitlab
