// Mass properties from a 2D shape, with the mass spread uniformly over its area.
#pragma once

#include "robots/description.h"

namespace gaitlab {

double shape_area(const Shape& shape);
// The mass properties of `shape` carrying `mass` kg uniformly over its area.
MassProperties compute_mass_properties(const Shape& shape, double mass);

}  // namespace gaitlab
