#include "apps/viz/frame.h"

#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "control/mirror.h"
#include "physics/geometry.h"

namespace gaitlab {
namespace {

constexpr Rgb kOutlineColour{0.07, 0.15, 0.30};
constexpr Rgb kGroundLineColour{0.33, 0.27, 0.20};
constexpr Rgb kMarkColour{0.97, 0.95, 0.90};
constexpr Rgb kTextColour{0.10, 0.10, 0.12};

void set_colour(cairo_t* cr, Rgb c) {
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

// Points on the outline of a body's shape, in the world (circles and caps sampled).
std::vector<Vec2> outline(const BodyDesc& body, const BodyState& pose) {
  const Shape& s = body.shape;
  std::vector<Vec2> local;
  switch (s.kind) {
    case ShapeKind::kBox:
      local = {{-s.half_extents.x, -s.half_extents.y},
               {s.half_extents.x, -s.half_extents.y},
               {s.half_extents.x, s.half_extents.y},
               {-s.half_extents.x, s.half_extents.y}};
      break;
    case ShapeKind::kPolygon:
      local = s.vertices;
      break;
    case ShapeKind::kCircle:
    case ShapeKind::kCapsule: {
      const double hl = s.kind == ShapeKind::kCapsule ? s.half_length : 0.0;
      for (int i = 0; i < 16; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 16;
        const double cx = std::cos(a) >= 0 ? hl : -hl;
        local.push_back({cx + s.radius * std::cos(a), s.radius * std::sin(a)});
      }
      break;
    }
  }
  for (Vec2& p : local) p = gaitlab::to_world(p, {pose.x, pose.y}, pose.angle);
  return local;
}

// Adds the shape's path in its body frame (cr's user space is the body frame, in metres).
void shape_path(cairo_t* cr, const Shape& s) {
  switch (s.kind) {
    case ShapeKind::kBox:
      cairo_rectangle(cr, -s.half_extents.x, -s.half_extents.y, 2 * s.half_extents.x,
                      2 * s.half_extents.y);
      break;
    case ShapeKind::kPolygon:
      for (std::size_t i = 0; i < s.vertices.size(); ++i) {
        if (i == 0) {
          cairo_move_to(cr, s.vertices[i].x, s.vertices[i].y);
        } else {
          cairo_line_to(cr, s.vertices[i].x, s.vertices[i].y);
        }
      }
      cairo_close_path(cr);
      break;
    case ShapeKind::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, 0.0, 0.0, s.radius, 0.0, 2 * std::numbers::pi);
      cairo_close_path(cr);
      break;
    case ShapeKind::kCapsule: {
      const double pi = std::numbers::pi;
      cairo_new_sub_path(cr);
      cairo_arc(cr, s.half_length, 0.0, s.radius, -0.5 * pi, 0.5 * pi);
      cairo_arc(cr, -s.half_length, 0.0, s.radius, 0.5 * pi, 1.5 * pi);
      cairo_close_path(cr);
      break;
    }
  }
}

// Which bodies are on the left (the far side of a side view): children of left joints.
std::vector<bool> far_side_bodies(const RobotDescription& robot) {
  std::vector<bool> far(robot.bodies.size(), false);
  try {
    const std::vector<JointMirror> mirrors = mirror_joints(robot);
    for (std::size_t j = 0; j < robot.joints.size(); ++j) {
      if (mirrors[j].side == Side::kLeft) far[robot.joints[j].child] = true;
    }
  } catch (const std::exception&) {
    // A robot without a usable left/right structure is drawn in one colour.
  }
  return far;
}

void draw_body(cairo_t* cr, const Camera& cam, const BodyDesc& body, const BodyState& pose,
               Rgb fill) {
  cairo_save(cr);
  const Vec2 p = cam.to_pixel({pose.x, pose.y});
  cairo_translate(cr, p.x, p.y);
  cairo_scale(cr, cam.scale, -cam.scale);
  cairo_rotate(cr, pose.angle);
  cairo_new_path(cr);
  shape_path(cr, body.shape);
  if (body.shape.kind == ShapeKind::kCircle) {
    // A spoke, so that a rolling wheel is seen to turn.
    cairo_move_to(cr, 0.0, 0.0);
    cairo_line_to(cr, body.shape.radius, 0.0);
  }
  cairo_restore(cr);  // the path stays, in pixels; stroke widths are in pixels
  set_colour(cr, fill);
  cairo_fill_preserve(cr);
  set_colour(cr, kOutlineColour);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);
}

void dot(cairo_t* cr, Vec2 p, double radius, Rgb fill, Rgb line) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, p.x, p.y, radius, 0.0, 2 * std::numbers::pi);
  set_colour(cr, fill);
  cairo_fill_preserve(cr);
  set_colour(cr, line);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

std::string metres(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g m", std::abs(x) < 1e-9 ? 0.0 : x);
  return buf;
}

void draw_ground(cairo_t* cr, const Camera& cam, const GroundProfile& ground) {
  const double step = 4.0;  // px between height samples
  cairo_new_path(cr);
  for (double px = -step; px <= cam.width + step; px += step) {
    const double x = cam.to_world({px, 0.0}).x;
    const Vec2 p = cam.to_pixel({x, ground(x)});
    cairo_line_to(cr, p.x, p.y);
  }
  cairo_path_t* top = cairo_copy_path(cr);
  cairo_line_to(cr, cam.width + step, cam.height + step);
  cairo_line_to(cr, -step, cam.height + step);
  cairo_close_path(cr);
  set_colour(cr, kGroundColour);
  cairo_fill(cr);
  cairo_append_path(cr, top);
  cairo_path_destroy(top);
  set_colour(cr, kGroundLineColour);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);

  // Distance marks every 0.5 m; labels on every mark, or every 1 m or 2 m when they would crowd.
  const double spacing = 0.5;
  double label_every = spacing;
  while (label_every * cam.scale < 48.0) label_every *= 2.0;
  const double left = cam.to_world({0.0, 0.0}).x, right = cam.to_world({double(cam.width), 0.0}).x;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  for (double k = std::floor(left / spacing); k * spacing <= right + spacing; k += 1.0) {
    const double x = k * spacing;
    const Vec2 p = cam.to_pixel({x, ground(x)});
    const bool labelled = std::abs(std::remainder(x, label_every)) < 1e-9;
    set_colour(cr, kMarkColour);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, p.x, p.y);
    cairo_line_to(cr, p.x, p.y + (labelled ? 10.0 : 6.0));
    cairo_stroke(cr);
    if (labelled) {
      const std::string text = metres(x);
      cairo_text_extents_t ext;
      cairo_text_extents(cr, text.c_str(), &ext);
      cairo_move_to(cr, p.x - ext.x_advance / 2, p.y + 12.0 + ext.height);
      cairo_show_text(cr, text.c_str());
    }
  }
}

// Top left; the type scales with the panel (15 px on a 360 px panel, 9 px at the smallest).
void draw_caption(cairo_t* cr, const FrameCaption& caption, int panel_height) {
  const double big = std::clamp(panel_height / 24.0, 9.0, 20.0);
  const double small = 0.85 * big;
  char line[128];
  std::snprintf(line, sizeof line, "t %.2f s   distance %+.2f m", caption.time,
                std::abs(caption.distance) < 0.005 ? 0.0 : caption.distance);
  set_colour(cr, kTextColour);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, big);
  cairo_move_to(cr, 0.7 * big, 1.5 * big);
  cairo_show_text(cr, caption.backend.c_str());
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, small);
  cairo_move_to(cr, 0.7 * big, 1.5 * big + 1.3 * small);
  cairo_show_text(cr, line);
  if (!caption.note.empty()) {
    set_colour(cr, kContactColour);
    cairo_move_to(cr, 0.7 * big, 1.5 * big + 2.6 * small);
    cairo_show_text(cr, caption.note.c_str());
  }
}

}  // namespace

void release_drawing_caches() {
  cairo_debug_reset_static_data();
  FcFini();
}

GroundProfile flat_ground(double height) {
  return [height](double) { return height; };
}

Vec2 robot_center_of_mass(const RobotDescription& robot, const State& state) {
  Vec2 sum;
  double mass = 0.0;
  for (int pass = 0; pass < 2 && mass <= 0.0; ++pass) {
    for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
      const BodyDesc& b = robot.bodies[i];
      if (pass == 0 && b.fixed) continue;
      const double m = pass == 0 ? b.mass.mass : 1.0;
      sum = sum + m * center_of_mass(b, state.bodies[i]);
      mass += m;
    }
  }
  return mass > 0.0 ? (1.0 / mass) * sum : Vec2{};
}

Camera fit_camera(const RobotDescription& robot, const State& state, double ground_height,
                  int width, int height) {
  double top = ground_height, min_x = std::numeric_limits<double>::infinity(), max_x = -min_x;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    for (Vec2 p : outline(robot.bodies[i], state.bodies[i])) {
      top = std::max(top, p.y);
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
    }
  }
  if (!(max_x > min_x)) min_x = max_x = 0.0;
  // Metres of world the panel shows vertically: the robot's height above the ground takes up
  // about two thirds of it (at least 1 m, so that a small box is seen on its ground), and its
  // width at most two thirds of the panel's width.
  const double aspect = double(width) / height;
  const double view_height =
      std::max({1.0, 1.5 * (top - ground_height), 1.5 * (max_x - min_x) / aspect});
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.scale = height / view_height;
  cam.center_y = ground_height + 0.3 * view_height;  // ground at 80% of the panel's height
  cam.center_x = robot_center_of_mass(robot, state).x;
  return cam;
}

Camera follow(const Camera& base, const RobotDescription& robot, const State& state,
              double ground_rise) {
  Camera cam = base;
  const Vec2 com = robot_center_of_mass(robot, state);
  cam.center_x = com.x;
  cam.center_y = std::max(base.center_y + ground_rise, com.y - base.height / (6.0 * base.scale));
  return cam;
}

void draw_frame(cairo_t* cr, const Camera& cam, const RobotDescription& robot, const State& state,
                const GroundProfile& ground, const FrameCaption& caption) {
  cairo_save(cr);
  cairo_rectangle(cr, 0.0, 0.0, cam.width, cam.height);
  cairo_clip(cr);
  set_colour(cr, kSkyColour);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);

  draw_ground(cr, cam, ground);

  const std::vector<bool> far = far_side_bodies(robot);
  for (bool far_pass : {true, false}) {
    for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
      if (far[i] != far_pass) continue;
      const BodyDesc& b = robot.bodies[i];
      const Rgb fill = b.fixed ? kFixedBodyColour : far_pass ? kFarBodyColour : kBodyColour;
      draw_body(cr, cam, b, state.bodies[i], fill);
    }
  }
  const double joint_radius = std::clamp(0.012 * cam.scale, 2.0, 4.0);
  for (const JointDesc& j : robot.joints) {
    dot(cr, cam.to_pixel(child_anchor(j, state)), joint_radius, {1.0, 1.0, 1.0}, kOutlineColour);
  }
  for (const ContactPoint& c : state.contacts) {
    dot(cr, cam.to_pixel(c.point), 2.5, kContactColour, kContactColour);
  }
  for (Vec2 a : state.anchors) {
    // A small triangle pinned to the ground at the anchor.
    const Vec2 p = cam.to_pixel(a);
    cairo_move_to(cr, p.x, p.y);
    cairo_line_to(cr, p.x - 5.0, p.y + 8.0);
    cairo_line_to(cr, p.x + 5.0, p.y + 8.0);
    cairo_close_path(cr);
    set_colour(cr, kAnchorColour);
    cairo_fill(cr);
  }
  draw_caption(cr, caption, cam.height);
  cairo_restore(cr);
}

}  // namespace gaitlab
