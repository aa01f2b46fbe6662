// Drawing one frame: a robot (its bodies as their true shapes, at the poses of a State), its
// joints, contact points and foot anchors, the ground with distance marks, and a caption, into
// a rectangle of a Cairo surface, seen through a Camera that follows the robot.
#pragma once

#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

// The palette, public so that tests can look for these colours in a picture.
inline constexpr Rgb kSkyColour{0.94, 0.95, 0.97};
inline constexpr Rgb kGroundColour{0.56, 0.47, 0.37};
inline constexpr Rgb kBodyColour{0.20, 0.45, 0.80};     // centre and right-side bodies
inline constexpr Rgb kFarBodyColour{0.47, 0.67, 0.92};  // left-side bodies, drawn behind
inline constexpr Rgb kFixedBodyColour{0.45, 0.45, 0.45};
inline constexpr Rgb kContactColour{0.85, 0.10, 0.10};
inline constexpr Rgb kAnchorColour{0.10, 0.65, 0.20};

// Ground height (m) at a world x. Flat ground now; terrain will be another function.
using GroundProfile = std::function<double(double x)>;
GroundProfile flat_ground(double height);

// World to pixels for one panel of width x height pixels: the world point (center_x, center_y)
// is at the middle of the panel, `scale` pixels per metre, y up in the world and down in pixels.
struct Camera {
  double center_x = 0.0, center_y = 0.0;
  double scale = 100.0;
  int width = 640, height = 360;

  Vec2 to_pixel(Vec2 w) const {
    return {0.5 * width + (w.x - center_x) * scale, 0.5 * height - (w.y - center_y) * scale};
  }
  Vec2 to_world(Vec2 p) const {
    return {center_x + (p.x - 0.5 * width) / scale, center_y - (0.5 * height - p.y) / scale};
  }
};

// The centre of mass of the robot's movable bodies (of all bodies if none moves).
Vec2 robot_center_of_mass(const RobotDescription& robot, const State& state);

// A camera for the robot in the pose of `state`: the scale makes the robot (its height above
// the ground, or its width) fill about two thirds of the panel, the ground sits at 80% of the
// panel's height, and the robot's centre of mass is in the middle horizontally.
Camera fit_camera(const RobotDescription& robot, const State& state, double ground_height,
                  int width, int height);
// The same camera moved to follow the robot: centred on its centre of mass in x, raised by
// `ground_rise` (how much higher the ground under the robot is than where it started), and
// moved further up when the centre of mass would leave the top third of the panel.
Camera follow(const Camera& base, const RobotDescription& robot, const State& state,
              double ground_rise = 0.0);

// What the caption of a frame says.
struct FrameCaption {
  std::string backend;
  double time = 0.0;      // s
  double distance = 0.0;  // m the centre of mass has moved forward since the start
  std::string note;       // e.g. why the simulation stopped; empty for none
};

// Draws a frame into the rectangle (0, 0, camera.width, camera.height) of cr's current user
// space (translate cr first to draw a panel elsewhere). cr's state is restored afterwards.
void draw_frame(cairo_t* cr, const Camera& camera, const RobotDescription& robot,
                const State& state, const GroundProfile& ground, const FrameCaption& caption);

// Frees what Cairo and fontconfig keep for the life of the process (font caches), so that a
// leak checker sees a clean exit. Call once, at the end of a program that drew frames, when no
// Cairo object is alive any more.
void release_drawing_caches();

}  // namespace gaitlab
