// Segment masses of a human body from its total mass and height, by regression equations on
// cadaver data (the source and its coefficients are in anthropometry.cc).
#pragma once

#include <optional>
#include <string_view>
#include <vector>
#include <string>

namespace gaitlab {

// Names a robot file may use as `segment = "..."` (one side of the body for paired segments).
const std::vector<std::string>& anthropometric_segments();

// The mass (kg) of one segment of a body of `body_mass` kg and `height` m, or nullopt when
// the segment name is unknown.
std::optional<double> segment_mass(std::string_view segment, double body_mass, double height);

}  // namespace gaitlab
