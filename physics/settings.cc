#include "physics/settings.h"

#include <algorithm>
#include <cmath>

namespace gaitlab {

double mix_friction(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return std::numeric_limits<double>::infinity();
  return std::sqrt(a * b);
}

double mix_restitution(double a, double b) { return std::max(a, b); }

WorldSettings with_defaults(WorldSettings settings, const WorldDefaults& defaults) {
  if (defaults.gravity) settings.gravity = *defaults.gravity;
  if (defaults.control_dt) settings.control_dt = *defaults.control_dt;
  if (defaults.substeps) settings.substeps = *defaults.substeps;
  if (defaults.ground_friction) settings.ground_friction = *defaults.ground_friction;
  if (defaults.ground_restitution) settings.ground_restitution = *defaults.ground_restitution;
  return settings;
}

}  // namespace gaitlab
