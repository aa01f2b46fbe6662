// An environment's picture as an RGB array: the frame render and play draw (apps/viz/frame.h),
// into memory instead of a file or a window.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "apps/viz/frame.h"
#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

// Follows one robot through an episode: the camera is fitted to the first State it draws after
// restart(), then follows the robot as render's movies do.
class FrameRgb {
 public:
  FrameRgb(int width, int height);  // throws std::invalid_argument unless both are in [16, 4096]
  int width() const { return width_; }
  int height() const { return height_; }
  // The next frame is of a new episode (the camera is fitted again).
  void restart() { fitted_ = false; }
  // Draws `state` into rgb (height x width x 3 bytes, row-major).
  void draw(const RobotDescription& robot, const WorldSettings& world, const State& state,
            const std::string& backend, std::span<std::uint8_t> rgb);

 private:
  int width_, height_;
  bool fitted_ = false;
  Camera camera_;
  double start_x_ = 0.0;
};

}  // namespace gaitlab
