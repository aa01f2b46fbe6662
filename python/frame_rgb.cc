#include "python/frame_rgb.h"

#include <cairo.h>

#include <memory>
#include <stdexcept>

namespace gaitlab {

FrameRgb::FrameRgb(int width, int height) : width_(width), height_(height) {
  for (const int size : {width, height}) {
    if (size < 16 || size > 4096)
      throw std::invalid_argument("render size " + std::to_string(width) + "x" +
                                  std::to_string(height) + ": each side must be in [16, 4096]");
  }
}

void FrameRgb::draw(const RobotDescription& robot, const WorldSettings& world, const State& state,
                    const std::string& backend, std::span<std::uint8_t> rgb) {
  if (!fitted_) {
    camera_ = fit_camera(robot, state, world.ground_height, width_, height_);
    start_x_ = robot_center_of_mass(robot, state).x;
    fitted_ = true;
  }
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_), cairo_surface_destroy);
  const std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                              cairo_destroy);
  const double x = robot_center_of_mass(robot, state).x;
  FrameCaption caption{backend, state.time, x - start_x_, ""};
  const GroundProfile ground = [&world](double at) { return world.ground_at(at); };
  draw_frame(cr.get(), follow(camera_, robot, state, world.ground_at(x) - world.ground_height),
             robot, state, ground, caption);
  cairo_surface_flush(surface.get());
  // RGB24 keeps each pixel in a native-endian 32-bit word, 0x00RRGGBB.
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  std::size_t out = 0;
  for (int row = 0; row < height_; ++row) {
    const auto* pixels = reinterpret_cast<const std::uint32_t*>(data + row * stride);
    for (int col = 0; col < width_; ++col) {
      rgb[out++] = static_cast<std::uint8_t>(pixels[col] >> 16);
      rgb[out++] = static_cast<std::uint8_t>(pixels[col] >> 8);
      rgb[out++] = static_cast<std::uint8_t>(pixels[col]);
    }
  }
}

}  // namespace gaitlab
