// The robot file loader: TOML (toml++) in, a validated RobotDescription out. The format is in
// robots/FORMAT.md. Every problem is one LoadError line
//   FILE:LINE:COLUMN: CONTEXT: KEY: what was wrong and what was expected
// where CONTEXT is `robot`, `world`, `body 'NAME'` or `joint 'NAME'` (`body #N` / `joint #N`,
// counted from 1, while the name is not known yet). The position is the offending value's, an
// unknown key's own position, or the enclosing table's when a key is missing.
#include "robots/loader.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "robots/anthropometry.h"
#include "robots/limits.h"
#include "robots/mass_properties.h"
#include "util/format.h"
#include "util/hash.h"
#include "util/toml_table.h"

namespace gaitlab {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr int kFormatVersion = 1;

// ---------------------------------------------------------------------------------------------
// Text helpers for messages (the rest are util/toml_table.h's).

std::string fmt(double v) {
  return message_number(v);
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    out += items[i];
  }
  return out;
}

std::string fmt(Vec2 v) {
  return "[" + fmt(v.x) + ", " + fmt(v.y) + "]";
}

// ---------------------------------------------------------------------------------------------
// The canonical serialization behind RobotDescription::hash: FNV-1a 64 over the loaded values
// (never the text), so whitespace, comments, key order and degrees-vs-radians spelling of the
// same number do not change it. Derived values (mass properties, local anchors) are left out:
// they follow from what is hashed.

void hash_vec(Fnv1a& h, Vec2 v) {
  h.real(v.x);
  h.real(v.y);
}

// A number of a [world] value as a double (a robot file may write 9 for 9.0); NaN otherwise.
double number_of(const Value& v) {
  if (const auto* d = std::get_if<double>(&v.v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v.v)) return static_cast<double>(*i);
  return std::numeric_limits<double>::quiet_NaN();
}

// The [world] settings. The five keys [world] had first are hashed as they always were, each
// as "absent" or its value, so that the hash of every robot file (and so every controller file
// made for one) stays what it was; every other key is hashed after them by name and value,
// only when set, in key order.
void hash_world(Fnv1a& h, const std::vector<Setting>& world) {
  const auto find = [&](std::string_view key) -> const Value* {
    const Value* found = nullptr;
    for (const Setting& s : world) {
      if (s.key == key) found = &s.value;  // the last one counts
    }
    return found;
  };
  for (const char* key :
       {"gravity", "control_dt", "substeps", "ground_friction", "ground_restitution"}) {
    const Value* v = find(key);
    h.u64(v != nullptr ? 1 : 0);
    if (v == nullptr) continue;
    if (const auto* list = std::get_if<ValueList>(&v->v); list != nullptr && list->size() == 2) {
      hash_vec(h, {number_of((*list)[0]), number_of((*list)[1])});
    } else if (const auto* i = std::get_if<std::int64_t>(&v->v);
               i != nullptr && std::string_view(key) == "substeps") {
      h.i64(*i);
    } else {
      h.real(number_of(*v));
    }
  }
  std::vector<const Setting*> others;
  for (const Setting& s : world) {
    const std::string_view k = s.key;
    if (k != "gravity" && k != "control_dt" && k != "substeps" && k != "ground_friction" &&
        k != "ground_restitution" && find(k) == &s.value) {
      others.push_back(&s);
    }
  }
  std::sort(others.begin(), others.end(),
            [](const Setting* a, const Setting* b) { return a->key < b->key; });
  for (const Setting* s : others) {
    h.str(s->key);
    h.str(to_toml_text(s->value));
  }
}

std::uint64_t canonical_hash(const RobotDescription& r) {
  Fnv1a h;
  h.str("gaitlab-robot/1");
  h.str(r.name);
  h.u64(r.bodies.size());
  for (const BodyDesc& b : r.bodies) {
    h.str(b.name);
    h.i64(static_cast<int>(b.shape.kind));
    switch (b.shape.kind) {
      case ShapeKind::kBox:
        hash_vec(h, b.shape.half_extents);
        break;
      case ShapeKind::kPolygon:
        h.u64(b.shape.vertices.size());
        for (Vec2 v : b.shape.vertices) hash_vec(h, v);
        break;
      case ShapeKind::kCircle:
        h.real(b.shape.radius);
        break;
      case ShapeKind::kCapsule:
        h.real(b.shape.radius);
        h.real(b.shape.half_length);
        break;
    }
    hash_vec(h, b.position);
    h.real(b.angle);
    h.real(b.mass.mass);
    h.real(b.friction);
    h.real(b.restitution);
    h.i64(static_cast<int>(b.role));
    h.u64(b.fixed ? 1 : 0);
    // Only when given, so that the hash of every file without the key stays what it was.
    if (!b.collision_group.empty()) {
      h.str("collision_group");
      h.str(b.collision_group);
    }
  }
  h.u64(r.joints.size());
  for (const JointDesc& j : r.joints) {
    h.str(j.name);
    h.i64(static_cast<int>(j.type));
    h.i64(j.parent);
    h.i64(j.child);
    hash_vec(h, j.anchor);
    h.u64(j.limited ? 1 : 0);
    if (j.limited) {
      h.real(j.lower);
      h.real(j.upper);
    }
    h.real(j.max_stiffness);
    h.real(j.max_torque);
    h.i64(j.mirror);
    // Only for prismatic joints, so that the hash of every revolute robot stays what it was.
    if (j.prismatic()) {
      hash_vec(h, j.axis);
      h.real(j.stiffness);
      h.real(j.rest);
      h.real(j.damping);
      h.u64(j.actuated ? 1 : 0);
    }
  }
  hash_world(h, r.world);
  return h.value();
}

// ---------------------------------------------------------------------------------------------
// The loader proper.

// The robot file's own kinds of value, on top of util/toml_table.h's.
class Table : public TomlTable {
 public:
  Table(const toml::table& table, std::string_view source, std::string context)
      : TomlTable(table, source, std::move(context)) {}

  // A problem of one value whose message is not about a key: "POS: CONTEXT: message".
  [[noreturn]] void fail_value(const toml::node& node, const std::string& message) const {
    throw_at(source(), node.source(),
             (context().empty() ? std::string() : context() + ": ") + message);
  }

  double friction(const toml::node& n, std::string_view key) const {
    const std::string expected =
        "a friction coefficient from 0 to " + fmt(kMaxFriction) + " or inf";
    if (const auto* text = n.as_string(); text != nullptr && text->get() == "inf") {
      fail_at(n, key,
              "expected " + expected + ", got the string \"inf\"; write inf without quotes");
    }
    const double v = number(n, key, expected);
    if (const std::string why = friction_problem(v); !why.empty()) fail_at(n, key, why);
    return v;
  }

  // An angle in radians; a value beyond a full turn is almost surely degrees.
  double radians(const toml::node& n, std::string_view key) const {
    const double v = finite(n, key, "an angle in radians");
    if (std::abs(v) > 2.0 * std::numbers::pi) {
      fail_at(n, key,
              "expected radians, at most 2 pi in size, got " + fmt(v) + "; for degrees write " +
                  std::string(key) + "_deg");
    }
    return v;
  }

  // A finite number within `bounds`.
  double bounded(const toml::node& n, std::string_view key, const Bounds& bounds) const {
    const double v =
        finite(n, key, std::string(bounds.what) + " (" + std::string(bounds.unit) + ")");
    if (const std::string why = out_of_bounds(v, bounds); !why.empty()) fail_at(n, key, why);
    return v;
  }

  // A positive length within kLengthBounds.
  double length(const toml::node& n, std::string_view key) const {
    positive(n, key, "m");  // its own message for 0 and negative lengths
    return bounded(n, key, kLengthBounds);
  }

  // A position or anchor [x, y] within kMaxDistance of the origin.
  Vec2 point(const toml::node& n, std::string_view key) const {
    const Vec2 p = vec2(n, key, "[x, y] (m)");
    if (const std::string why = distance_problem(p); !why.empty()) fail_at(n, key, why);
    return p;
  }

  // An angle in degrees, within a full turn (Box2D keeps angles as float).
  double degrees(const toml::node& n, std::string_view key) const {
    const double v = finite(n, key, "an angle in degrees");
    if (std::abs(v) > kMaxAngleDegrees) {
      fail_at(n, key,
              "expected degrees, at most " + fmt(kMaxAngleDegrees) + " in size, got " + fmt(v));
    }
    return v;
  }

  double restitution(const toml::node& n, std::string_view key) const {
    const std::string expected = "a restitution from 0 to 1";
    const double v = number(n, key, expected);
    if (!(v >= 0.0 && v <= 1.0)) fail_at(n, key, "expected " + expected + ", got " + fmt(v));
    return v;
  }

  // `[x, y]`: exactly two finite numbers.
  Vec2 vec2(const toml::node& n, std::string_view key, const std::string& what) const {
    const auto [x, y] = pair(n, key, what);
    return {x, y};
  }

  // An angle given as `KEY` (radians) or `KEY_deg` (degrees), not both; nullptr if neither.
  const toml::node* either(std::string_view radians_key, std::string_view degrees_key,
                           bool* in_degrees) const {
    const toml::node* r = get(radians_key);
    const toml::node* d = get(degrees_key);
    if (r != nullptr && d != nullptr) {
      // Point at whichever of the two comes second in the file.
      const auto at = [](const toml::node* n) {
        return std::pair(n->source().begin.line, n->source().begin.column);
      };
      const bool degrees_later = at(d) > at(r);
      fail_at(degrees_later ? *d : *r, degrees_later ? degrees_key : radians_key,
              "give either " + std::string(radians_key) + " (radians) or " +
                  std::string(degrees_key) + " (degrees), not both");
    }
    *in_degrees = d != nullptr;
    return d != nullptr ? d : r;
  }
};

class Loader {
 public:
  explicit Loader(std::string_view source) : source_(source) {}

  RobotDescription load(std::string_view text);

 private:
  Table table(const toml::table& t, std::string context) const {
    return Table(t, source_, std::move(context));
  }

  void read_robot(const Table& root);
  void read_world(const Table& root);
  void read_body(Table t);
  void read_shape(const Table& t, BodyDesc& body);
  void read_polygon(const Table& t, Shape& shape);
  void read_mass(const Table& t, BodyDesc& body);
  void read_joint(Table t, std::size_t index);
  void read_joint_bodies(const Table& t, JointDesc& joint);
  void read_joint_anchor(const Table& t, JointDesc& joint);
  void read_joint_limits(const Table& t, JointDesc& joint);
  void read_joint_type(const Table& t, JointDesc& joint);
  void read_joint_strength(const Table& t, JointDesc& joint);
  void read_prismatic(const Table& t, JointDesc& joint);
  void check_mirrors();
  void check_tree();
  std::string source_;
  RobotDescription robot_;
  std::optional<double> robot_mass_;
  std::optional<double> robot_height_;
  std::vector<const toml::table*> joint_tables_;
  std::vector<std::string> mirror_names_;  // per joint, "" when none
  std::vector<int> joint_of_child_;        // per body, the joint it hangs from, or -1
};

RobotDescription Loader::load(std::string_view text) {
  const toml::table doc = parse_toml(text, source_);
  const Table root = table(doc, "");
  root.check_keys({"format", "robot", "world", "body", "joint"});
  if (const toml::node* f = root.get("format")) {
    const auto* v = f->as_integer();
    if (v == nullptr) root.fail_at(*f, "format", "expected the integer 1, got " + type_name(*f));
    if (v->get() != kFormatVersion) {
      root.fail_at(*f, "format",
                   "version " + std::to_string(v->get()) + " is not supported; expected 1");
    }
  }
  read_robot(root);
  read_world(root);

  const std::vector<const toml::table*> bodies = root.array_of_tables("body", true);
  if (bodies.size() > kMaxBodies) {
    root.fail_at(
        *root.get("body"), "body",
        std::to_string(bodies.size()) + " bodies; expected at most " + std::to_string(kMaxBodies));
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    read_body(table(*bodies[i], "body #" + std::to_string(i + 1)));
  }
  joint_of_child_.assign(robot_.bodies.size(), -1);
  joint_tables_ = root.array_of_tables("joint", false);
  for (std::size_t i = 0; i < joint_tables_.size(); ++i) {
    read_joint(table(*joint_tables_[i], "joint #" + std::to_string(i + 1)), i);
  }
  check_mirrors();
  check_tree();

  robot_.source = source_;
  robot_.hash = canonical_hash(robot_);
  return std::move(robot_);
}

void Loader::read_robot(const Table& root) {
  const toml::node* n = root.get("robot");
  if (n == nullptr) root.fail_missing("robot", "a [robot] table with at least name = \"...\"");
  const auto* t = n->as_table();
  if (t == nullptr) root.fail_at(*n, "robot", "expected a table [robot], got " + type_name(*n));
  const Table robot = table(*t, "robot");
  robot.check_keys({"name", "mass", "height"});
  robot_.name = robot.name(robot.required("name", "name = \"...\""), "name");
  // Mass and height feed the anthropometric regressions; catch the wrong units early.
  if (const toml::node* m = robot.get("mass")) {
    robot_mass_ = robot.positive(*m, "mass", "kg");
    if (*robot_mass_ > 500.0) {
      robot.fail_at(*m, "mass",
                    "expected a human body mass in kg (at most 500), got " + fmt(*robot_mass_));
    }
  }
  if (const toml::node* h = robot.get("height")) {
    robot_height_ = robot.positive(*h, "height", "m");
    if (*robot_height_ > 3.0) {
      robot.fail_at(*h, "height",
                    "expected a human height in metres (at most 3), got " + fmt(*robot_height_) +
                        "; centimetres?");
    }
  }
}

// [world] and its engine tables ([world.ode], ...) become settings, each with its position;
// they are checked, against the one definition of the world's keys and each engine's options,
// when a world is made from them (physics/world.h: world_for).
void Loader::read_world(const Table& root) {
  const toml::table* world = root.table("world");
  if (world == nullptr) return;
  robot_.world = settings_of(*world, source_);
  for (auto&& [key, node] : *world) {
    const toml::table* engine = node.as_table();
    if (engine == nullptr) continue;
    const std::string name(key.str());
    const Table t = table(*engine, "world." + name);
    for (auto&& [option, value] : *engine) {
      if (value.is_table()) t.fail_at(value, option.str(), "expected a value, got a table");
    }
    const std::vector<Setting> options = settings_of(*engine, source_, name + ".");
    robot_.world.insert(robot_.world.end(), options.begin(), options.end());
  }
}

void Loader::read_body(Table t) {
  t.use_name_in_context("body");
  t.check_keys({"name", "shape", "size", "vertices", "radius", "length", "position", "angle",
                "angle_deg", "mass", "segment", "density", "friction", "restitution", "role",
                "fixed", "collision_group"});
  BodyDesc body;
  const toml::node& name_node = t.required("name", "name = \"...\" (a unique body name)");
  body.name = t.name(name_node, "name");
  if (body.name == "ground") {
    t.fail_at(name_node, "name",
              "'ground' is reserved for the world's ground; expected another name");
  }
  const int existing = robot_.find_body(body.name);
  t.set_context("body " + in_quotes(body.name));
  if (existing >= 0) {
    t.fail_at(name_node, "name",
              in_quotes(body.name) + " is already the name of body #" +
                  std::to_string(existing + 1) + "; body names must be unique");
  }

  if (const toml::node* f = t.get("fixed")) body.fixed = t.boolean(*f, "fixed");
  if (const toml::node* g = t.get("collision_group")) {
    body.collision_group = t.name(*g, "collision_group");
  }
  read_shape(t, body);
  body.position = t.point(t.required("position", "position = [x, y] (m)"), "position");
  bool degrees = false;
  if (const toml::node* a = t.either("angle", "angle_deg", &degrees)) {
    body.angle = degrees ? t.degrees(*a, "angle_deg") * kDegree : t.radians(*a, "angle");
  }
  read_mass(t, body);
  if (const toml::node* f = t.get("friction")) body.friction = t.friction(*f, "friction");
  if (const toml::node* r = t.get("restitution"))
    body.restitution = t.restitution(*r, "restitution");
  if (const toml::node* r = t.get("role")) {
    const std::string role = t.string(*r, "role");
    if (role == "head") {
      body.role = BodyRole::kHead;
    } else if (role == "left_foot") {
      body.role = BodyRole::kLeftFoot;
    } else if (role == "right_foot") {
      body.role = BodyRole::kRightFoot;
    } else {
      t.fail_at(*r, "role",
                "unknown role " + in_quotes(role) + "; expected head, left_foot or right_foot");
    }
    const int holder = robot_.body_with_role(body.role);
    if (holder >= 0) {
      t.fail_at(*r, "role",
                "role " + in_quotes(role) + " is already given to body " +
                    in_quotes(robot_.bodies[holder].name) + "; each role goes to at most one body");
    }
  }
  robot_.bodies.push_back(std::move(body));
}

// vertices: 3 to 8 points of a strictly convex polygon with an area, stored counter-clockwise.
void Loader::read_polygon(const Table& t, Shape& s) {
  const toml::node& n =
      t.required("vertices", "vertices = [[x, y], ...] (3 to 8 points) for a polygon");
  const auto* a = n.as_array();
  if (a == nullptr) {
    t.fail_at(n, "vertices",
              "expected an array of 3 to 8 points [[x, y], ...], got " + type_name(n));
  }
  if (a->size() < 3 || a->size() > 8) {
    t.fail_at(n, "vertices", "expected 3 to 8 points, got " + std::to_string(a->size()));
  }
  for (const toml::node& e : *a) {
    s.vertices.push_back(t.vec2(e, "vertices", "[x, y] (m) for each point"));
  }
  if (const std::string why = polygon_problem(s.vertices); !why.empty()) {
    t.fail_at(n, "vertices", why);
  }
  double twice_area = 0.0;
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    const Vec2 p = s.vertices[i], q = s.vertices[(i + 1) % s.vertices.size()];
    twice_area += p.x * q.y - p.y * q.x;
  }
  if (twice_area < 0.0) std::reverse(s.vertices.begin(), s.vertices.end());
}

void Loader::read_shape(const Table& t, BodyDesc& body) {
  const toml::node& shape_node =
      t.required("shape", "shape = \"box\" | \"polygon\" | \"circle\" | \"capsule\"");
  const std::string kind = t.string(shape_node, "shape");
  std::vector<std::string> uses;
  if (kind == "box") {
    body.shape.kind = ShapeKind::kBox;
    uses = {"size"};
  } else if (kind == "polygon") {
    body.shape.kind = ShapeKind::kPolygon;
    uses = {"vertices"};
  } else if (kind == "circle") {
    body.shape.kind = ShapeKind::kCircle;
    uses = {"radius"};
  } else if (kind == "capsule") {
    body.shape.kind = ShapeKind::kCapsule;
    uses = {"radius", "length"};
  } else {
    t.fail_at(shape_node, "shape",
              "unknown shape " + in_quotes(kind) + "; expected box, polygon, circle or capsule");
  }
  // A size key the shape does not use is a mistake (a box with a radius): say so.
  for (const char* key : {"size", "vertices", "radius", "length"}) {
    const toml::node* n = t.get(key);
    if (n != nullptr && std::find(uses.begin(), uses.end(), key) == uses.end()) {
      t.fail_at(
          *n, key,
          "not used by shape " + in_quotes(kind) + " (a " + kind + " takes " + join(uses) + ")");
    }
  }
  Shape& s = body.shape;
  switch (s.kind) {
    case ShapeKind::kBox: {
      const toml::node& n = t.required("size", "size = [width, height] (m) for a box");
      const Vec2 size = t.vec2(n, "size", "[width, height] (m)");
      if (!(size.x > 0.0 && size.y > 0.0)) {
        t.fail_at(n, "size", "expected a positive width and height (m), got " + fmt(size));
      }
      for (const double side : {size.x, size.y}) {
        if (const std::string why = out_of_bounds(side, kLengthBounds); !why.empty()) {
          t.fail_at(n, "size", why);
        }
      }
      s.half_extents = 0.5 * size;
      break;
    }
    case ShapeKind::kCircle:
      s.radius = t.length(t.required("radius", "radius = R (m) for a circle"), "radius");
      break;
    case ShapeKind::kCapsule:
      s.radius = t.length(t.required("radius", "radius = R (m) for a capsule"), "radius");
      s.half_length = 0.5 * t.length(t.required("length",
                                                "length = L (m), the distance between the cap "
                                                "centres, for a capsule"),
                                     "length");
      break;
    case ShapeKind::kPolygon:
      read_polygon(t, s);
      break;
  }
}

void Loader::read_mass(const Table& t, BodyDesc& body) {
  const toml::node* given = nullptr;
  std::string given_key;
  for (const char* key : {"mass", "segment", "density"}) {
    const toml::node* n = t.get(key);
    if (n == nullptr) continue;
    if (given != nullptr) {
      t.fail_at(*n, key,
                "give only one of mass, segment and density (" + given_key + " is already given)");
    }
    given = n;
    given_key = key;
  }
  double mass = 0.0;
  if (given == nullptr) {
    if (!body.fixed) {
      t.fail_missing("mass",
                     "mass = M (kg), segment = \"NAME\" (anthropometry) or density = D (kg/m^2)");
    }
  } else if (given_key == "mass") {
    t.positive(*given, "mass", "kg");
    mass = t.bounded(*given, "mass", kMassBounds);
  } else if (given_key == "density") {
    const double density = t.positive(*given, "density", "kg/m^2");
    const double area = shape_area(body.shape);
    mass = density * area;
    if (const std::string why = out_of_bounds(mass, kMassBounds); !why.empty()) {
      t.fail_at(*given, "density",
                "gives a mass of " + fmt(mass) + " kg (" + fmt(density) + " kg/m^2 times " +
                    fmt(area) + " m^2); " + why.substr(0, why.find(", got")));
    }
  } else {
    const std::string segment = t.string(*given, "segment");
    if (!robot_mass_ || !robot_height_) {
      t.fail_at(*given, "segment",
                "needs the body's total mass and height: expected mass = M (kg) and height = H "
                "(m) in [robot]");
    }
    const std::optional<double> m = segment_mass(segment, *robot_mass_, *robot_height_);
    if (!m) {
      t.fail_at(*given, "segment",
                "unknown segment " + in_quotes(segment) + "; expected one of " +
                    join(anthropometric_segments()));
    }
    if (!(*m > 0.0)) {
      t.fail_at(*given, "segment",
                "the regression gives " + fmt(*m) + " kg for " + in_quotes(segment) + " at mass " +
                    fmt(*robot_mass_) + " kg and height " + fmt(*robot_height_) +
                    " m; expected an adult's mass and height");
    }
    if (const std::string why = out_of_bounds(*m, kMassBounds); !why.empty()) {
      t.fail_at(*given, "segment",
                "the regression gives " + fmt(*m) + " kg for " + in_quotes(segment) + "; " + why);
    }
    mass = *m;
  }
  body.mass = compute_mass_properties(body.shape, mass);
  if (given != nullptr && !body.fixed) {
    if (const std::string why = mass_properties_problem(body.mass); !why.empty()) {
      // A centre of mass far from the origin is the polygon's doing.
      if (body.shape.kind == ShapeKind::kPolygon) t.fail_at(*t.get("vertices"), "vertices", why);
      t.fail_at(*given, given_key, why);
    }
  }
}

// parent and child: the messages read `joint 'knee_l': parent 'thigh_x' is not a body`.
void Loader::read_joint_bodies(const Table& t, JointDesc& joint) {
  const toml::node& parent_node = t.required("parent", "parent = \"BODY\" or \"ground\"");
  const std::string parent = t.string(parent_node, "parent");
  if (parent == "ground") {
    joint.parent = kGround;
  } else {
    joint.parent = robot_.find_body(parent);
    if (joint.parent < 0) {
      t.fail_value(parent_node, "parent " + in_quotes(parent) + " is not a body");
    }
  }
  const toml::node& child_node = t.required("child", "child = \"BODY\"");
  const std::string child = t.string(child_node, "child");
  if (child == "ground") {
    t.fail_value(child_node,
                 "child 'ground' is the static ground and cannot be a child; expected a body name");
  }
  joint.child = robot_.find_body(child);
  if (joint.child < 0) {
    t.fail_value(child_node, "child " + in_quotes(child) + " is not a body");
  }
  if (joint.child == joint.parent) {
    t.fail_value(child_node, "child " + in_quotes(child) +
                                 " is also the parent; expected two different bodies");
  }
  if (const int other = joint_of_child_[joint.child]; other >= 0) {
    t.fail_value(child_node, "child " + in_quotes(child) + " is already the child of joint " +
                                 in_quotes(robot_.joints[other].name) +
                                 "; a body hangs from at most one joint");
  }
  const BodyDesc& child_body = robot_.bodies[joint.child];
  const BodyDesc* parent_body = joint.parent == kGround ? nullptr : &robot_.bodies[joint.parent];
  if (child_body.fixed && (parent_body == nullptr || parent_body->fixed)) {
    t.fail_value(child_node, "joins " + in_quotes(parent) + " and " + in_quotes(child) +
                                 ", which are both static; expected at least one moving body");
  }
}

// The anchor may lie anywhere within kMaxDistance of the origin: no engine needs it on or near
// the bodies it joins, and a bob on a long light link (a pendulum, a double pendulum of point
// masses) has it far from both.
void Loader::read_joint_anchor(const Table& t, JointDesc& joint) {
  joint.anchor = t.point(t.required("anchor", "anchor = [x, y] (m)"), "anchor");
}

// limits (radians) or limits_deg, relative to the initial pose: lower <= 0 <= upper.
void Loader::read_joint_limits(const Table& t, JointDesc& joint) {
  bool degrees = false;
  if (const toml::node* n = t.either("limits", "limits_deg", &degrees)) {
    const char* key = degrees ? "limits_deg" : "limits";
    const Vec2 v =
        t.vec2(*n, key, degrees ? "[lower, upper] (degrees)" : "[lower, upper] (radians)");
    if (!(v.x < v.y)) {
      t.fail_at(*n, key,
                "lower " + fmt(v.x) + " is not less than upper " + fmt(v.y) +
                    "; expected [lower, upper] with lower < upper");
    }
    if (v.x > 0.0 || v.y < 0.0) {
      t.fail_at(*n, key,
                fmt(v) +
                    " does not contain 0, the initial pose; limits are relative to "
                    "the initial pose, expected lower <= 0 <= upper");
    }
    const double full_turn = degrees ? 360.0 : 2.0 * std::numbers::pi;
    if (v.y - v.x > full_turn) {
      t.fail_at(*n, key,
                fmt(v) + " spans more than a full turn; expected " +
                    (degrees ? std::string("degrees within 360")
                             : std::string("radians within 2 pi (for degrees write limits_deg)")));
    }
    joint.limited = true;
    joint.lower = degrees ? v.x * kDegree : v.x;
    joint.upper = degrees ? v.y * kDegree : v.y;
  }
}

// `type`: revolute (the default) or prismatic. A key that only the other type uses is a mistake
// (a revolute joint with an axis): say so, as for a shape's keys.
void Loader::read_joint_type(const Table& t, JointDesc& joint) {
  std::string type = "revolute";
  if (const toml::node* n = t.get("type")) {
    type = t.string(*n, "type");
    if (type == "prismatic") {
      joint.type = JointType::kPrismatic;
    } else if (type != "revolute") {
      t.fail_at(*n, "type",
                "unknown joint type " + in_quotes(type) + "; expected 'revolute' or 'prismatic'");
    }
  }
  const std::vector<std::string> prismatic_only = {"axis",    "stiffness", "rest",
                                                   "damping", "actuated",  "max_force"};
  const std::vector<std::string> revolute_only = {"limits_deg", "max_torque"};
  const std::vector<std::string>& unused = joint.prismatic() ? revolute_only : prismatic_only;
  const char* other = joint.prismatic() ? "revolute" : "prismatic";
  for (const std::string& key : unused) {
    if (const toml::node* n = t.get(key)) {
      t.fail_at(*n, key,
                "not used by a " + type + " joint (only " + other + " joints take " + key + ")");
    }
  }
}

// max_stiffness and max_torque (a prismatic joint: max_force), what the controller may use.
void Loader::read_joint_strength(const Table& t, JointDesc& joint) {
  const bool linear = joint.prismatic();
  if (const toml::node* n = t.get("max_stiffness")) {
    t.non_negative(*n, "max_stiffness", linear ? "N/m" : "N m/rad");
    joint.max_stiffness =
        t.bounded(*n, "max_stiffness", linear ? kLinearStiffnessBounds : kStiffnessBounds);
  }
  const char* force_key = linear ? "max_force" : "max_torque";
  if (const toml::node* n = t.get(force_key)) {
    t.non_negative(*n, force_key, linear ? "N" : "N m");
    joint.max_torque = t.bounded(*n, force_key, linear ? kForceBounds : kTorqueBounds);
  }
  if (!linear || joint.actuated) return;
  // A passive prismatic joint has no controller: what only a controller uses is a mistake.
  for (const char* key : {"max_stiffness", "max_force"}) {
    if (const toml::node* n = t.get(key)) {
      t.fail_at(*n, key, "only an actuated prismatic joint takes it; add actuated = true");
    }
  }
}

// A prismatic joint's axis (in the parent's frame), its limits in metres and its spring and
// damper; the rest position lies within the limits.
void Loader::read_prismatic(const Table& t, JointDesc& joint) {
  const toml::node& axis_node = t.required("axis", "axis = [x, y] (in the parent's frame)");
  const Vec2 axis = t.vec2(axis_node, "axis", "[x, y] (a direction in the parent's frame)");
  const double length = std::hypot(axis.x, axis.y);
  if (!(length > 1e-9)) {
    t.fail_at(axis_node, "axis",
              "the direction " + fmt(axis) + " has no length; expected [x, y], not both 0");
  }
  joint.axis = (1.0 / length) * axis;
  if (const toml::node* n = t.get("limits")) {
    const Vec2 v = t.vec2(*n, "limits", "[lower, upper] (m)");
    if (!(v.x < v.y)) {
      t.fail_at(*n, "limits",
                "lower " + fmt(v.x) + " is not less than upper " + fmt(v.y) +
                    "; expected [lower, upper] with lower < upper");
    }
    if (v.x > 0.0 || v.y < 0.0) {
      t.fail_at(*n, "limits",
                fmt(v) +
                    " does not contain 0, the initial pose; limits are relative to the initial "
                    "pose, expected lower <= 0 <= upper");
    }
    if (v.y - v.x > kMaxTravel) {
      t.fail_at(*n, "limits", fmt(v) + " spans more than " + fmt(kMaxTravel) + " m");
    }
    joint.limited = true;
    joint.lower = v.x;
    joint.upper = v.y;
  }
  if (const toml::node* n = t.get("actuated")) joint.actuated = t.boolean(*n, "actuated");
  if (joint.actuated && !joint.limited) {
    t.fail_at(*t.get("actuated"), "actuated",
              "an actuated prismatic joint needs limits = [lower, upper] (m), the range the "
              "controller's rest position is chosen in");
  }
  if (joint.actuated) {
    for (const char* key : {"stiffness", "rest"}) {
      if (const toml::node* n = t.get(key)) {
        t.fail_at(*n, key,
                  "an actuated joint's spring comes from the controller; give max_stiffness "
                  "instead, or remove actuated");
      }
    }
  }
  if (const toml::node* n = t.get("stiffness")) {
    t.non_negative(*n, "stiffness", "N/m");
    joint.stiffness = t.bounded(*n, "stiffness", kLinearStiffnessBounds);
  }
  if (const toml::node* n = t.get("damping")) {
    t.non_negative(*n, "damping", "N s/m");
    joint.damping = t.bounded(*n, "damping", kLinearDampingBounds);
  }
  if (const toml::node* n = t.get("rest")) {
    const double rest = t.finite(*n, "rest", "a position along the axis (m)");
    const double lo = joint.limited ? joint.lower : -kMaxTravel;
    const double hi = joint.limited ? joint.upper : kMaxTravel;
    if (!(rest >= lo && rest <= hi)) {
      t.fail_at(*n, "rest",
                fmt(rest) + " m is outside " + (joint.limited ? "the limits " : "") + "[" +
                    fmt(lo) + ", " + fmt(hi) + "] m");
    }
    joint.rest = rest;
  }
}

void Loader::read_joint(Table t, std::size_t index) {
  t.use_name_in_context("joint");
  t.check_keys({"name", "type", "parent", "child", "anchor", "limits", "limits_deg",
                "max_stiffness", "max_torque", "mirror", "axis", "stiffness", "rest", "damping",
                "actuated", "max_force"});
  JointDesc joint;
  const toml::node& name_node = t.required("name", "name = \"...\" (a unique joint name)");
  joint.name = t.name(name_node, "name");
  const int existing = robot_.find_joint(joint.name);
  t.set_context("joint " + in_quotes(joint.name));
  if (existing >= 0) {
    t.fail_at(name_node, "name",
              in_quotes(joint.name) + " is already the name of joint #" +
                  std::to_string(existing + 1) + "; joint names must be unique");
  }
  read_joint_type(t, joint);

  read_joint_bodies(t, joint);
  const BodyDesc& child_body = robot_.bodies[joint.child];
  const BodyDesc* parent_body = joint.parent == kGround ? nullptr : &robot_.bodies[joint.parent];
  read_joint_anchor(t, joint);
  if (joint.prismatic()) {
    read_prismatic(t, joint);
  } else {
    read_joint_limits(t, joint);
  }
  read_joint_strength(t, joint);
  std::string mirror;
  if (const toml::node* n = t.get("mirror")) mirror = t.name(*n, "mirror");

  // Derived values.
  const double parent_angle = parent_body == nullptr ? 0.0 : parent_body->angle;
  joint.reference_angle = child_body.angle - parent_angle;
  joint.local_anchor_parent =
      parent_body == nullptr ? joint.anchor
                             : to_local(joint.anchor, parent_body->position, parent_body->angle);
  joint.local_anchor_child = to_local(joint.anchor, child_body.position, child_body.angle);

  joint_of_child_[joint.child] = static_cast<int>(index);
  mirror_names_.push_back(mirror);
  robot_.joints.push_back(std::move(joint));
}

void Loader::check_mirrors() {
  for (std::size_t i = 0; i < robot_.joints.size(); ++i) {
    const std::string& partner = mirror_names_[i];
    if (partner.empty()) continue;
    const Table t = table(*joint_tables_[i], "joint " + in_quotes(robot_.joints[i].name));
    const toml::node& n = *t.get("mirror");
    const std::string& self = robot_.joints[i].name;
    const int j = robot_.find_joint(partner);
    if (j < 0) t.fail_at(n, "mirror", in_quotes(partner) + " is not a joint");
    if (j == static_cast<int>(i)) t.fail_at(n, "mirror", "a joint cannot be its own mirror");
    const std::string& back = mirror_names_[j];
    if (back.empty()) {
      t.fail_at(n, "mirror",
                "joint " + in_quotes(partner) + " does not name " + in_quotes(self) +
                    " back; expected mirror = " + quote_for_message(self, '"') + " in joint " +
                    in_quotes(partner));
    }
    if (back != self) {
      t.fail_at(n, "mirror",
                "joint " + in_quotes(partner) + " names " + in_quotes(back) +
                    " as its mirror, not " + in_quotes(self) +
                    "; mirror partners must name each other");
    }
    const JointDesc& a = robot_.joints[i];
    const JointDesc& b = robot_.joints[static_cast<std::size_t>(j)];
    if (a.type != b.type || a.driven() != b.driven()) {
      const auto kind = [](const JointDesc& d) {
        return std::string(!d.prismatic() ? "revolute"
                           : d.actuated   ? "actuated prismatic"
                                          : "passive prismatic");
      };
      t.fail_at(n, "mirror",
                "joint " + in_quotes(partner) + " is " + kind(b) + ", this one " + kind(a) +
                    "; mirror partners are joints of one kind");
    }
    robot_.joints[i].mirror = j;
  }
}

// Every body hangs from at most one joint (checked as joints are read), so a loop shows as a
// walk up the parents that comes back to where it started.
void Loader::check_tree() {
  for (std::size_t start = 0; start < robot_.joints.size(); ++start) {
    const int first = robot_.joints[start].child;
    std::vector<std::string> path = {robot_.bodies[first].name};
    int body = robot_.joints[start].parent;
    for (std::size_t steps = 0; body != kGround && steps <= robot_.joints.size(); ++steps) {
      path.push_back(robot_.bodies[body].name);
      if (body == first) {
        std::string chain;
        for (const std::string& link : path) {
          if (!chain.empty()) chain += " -> ";
          chain += in_quotes(link);
        }
        const Table t =
            table(*joint_tables_[start], "joint " + in_quotes(robot_.joints[start].name));
        t.fail_here("the joints form a loop (from child to parent: " + chain +
                    "); expected a tree of bodies");
      }
      const int up = joint_of_child_[body];
      if (up < 0) break;
      body = robot_.joints[up].parent;
    }
  }
}

}  // namespace

RobotDescription parse_robot(std::string_view text, std::string_view source) {
  try {
    return Loader(source).load(text);
  } catch (const TomlError& e) {
    throw LoadError(e.what());
  } catch (const LoadError&) {
    throw;
  } catch (const std::exception& e) {
    // Nothing else should escape; if it does, it still is one line naming the file.
    throw LoadError(std::string(source) + ":1:1: internal error while loading: " + e.what());
  }
}

RobotDescription load_robot(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_text_file(path.string(), "a robot file (.toml)");
  } catch (const TomlError& e) {
    throw LoadError(e.what());
  }
  return parse_robot(text, path.string());
}

}  // namespace gaitlab
