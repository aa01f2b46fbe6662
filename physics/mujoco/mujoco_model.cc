#include "physics/mujoco/mujoco_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>

#include "physics/engine_rules.h"
#include "physics/error.h"
#include "physics/mujoco/mujoco_backend.h"

namespace gaitlab {

namespace {

// Every number in the MJCF text with all its digits, so the model has exactly the
// description's masses, inertias and positions.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
// A point of the description's plane in MuJoCo's coordinates: (x, y) -> (x, 0, y).
std::string point(Vec2 p) {
  return num(p.x) + " 0 " + num(p.y);
}
// A rotation by `angle` counter-clockwise in the description's plane: about MuJoCo's -y.
std::string rotation(double angle) {
  return "0 -1 0 " + num(angle);
}

// A model element's name: a prefix and a description index ("b3": body 3). Appended rather than
// "b" + std::to_string(b), on which GCC 12 warns wrongly (-Wrestrict).
std::string named(const char* prefix, std::size_t index) {
  std::string out(prefix);
  out += std::to_string(index);
  return out;
}

// The link of a body that hangs from a joint: a hinge or a slide, `reversed` when the
// description's child is MuJoCo's parent. A reversed hinge turns the other way, and a reversed
// slide's axis points back (the parent moves against the axis as the child moves along it), so
// that qpos is the description's joint coordinate either way.
MujocoLink joint_link(const JointDesc& jd, bool reversed) {
  MujocoLink l;
  l.kind = jd.prismatic() ? MujocoLink::kSlide : MujocoLink::kHinge;
  l.rho = reversed ? -jd.reference_angle : jd.reference_angle;
  l.sign = reversed ? -1.0 : 1.0;
  l.at_parent = reversed ? jd.local_anchor_child : jd.local_anchor_parent;
  l.at_body = reversed ? jd.local_anchor_parent : jd.local_anchor_child;
  const Vec2 in_child = rotate(jd.axis, -jd.reference_angle);  // the axis in the child's frame
  l.axis_body = reversed ? -1.0 * jd.axis : in_child;
  l.axis_parent = reversed ? -1.0 * in_child : jd.axis;
  return l;
}

// The kinematic tree (MujocoLink): fixed bodies first, then the bodies hanging from the ground,
// then one floating root per remaining group, preferring a body that is no joint's child (the
// description's own root); each grown breadth-first along the joints.
std::vector<MujocoLink> build_tree(const RobotDescription& robot) {
  const int n = static_cast<int>(robot.bodies.size());
  std::vector<MujocoLink> links;
  std::vector<char> placed(static_cast<std::size_t>(n), 0);
  std::vector<char> used(robot.joints.size(), 0);
  auto grow = [&](std::size_t from) {
    for (std::size_t i = from; i < links.size(); ++i) {
      const int u = links[i].body;
      for (std::size_t j = 0; j < robot.joints.size(); ++j) {
        const JointDesc& jd = robot.joints[j];
        if (used[j] || (jd.parent != u && jd.child != u)) continue;
        const int v = jd.parent == u ? jd.child : jd.parent;
        if (v == kGround || placed[static_cast<std::size_t>(v)]) {
          throw SimulationError("backend mujoco: joint '" + jd.name + "' of robot '" + robot.name +
                                "' closes a loop; MuJoCo's joints build a tree");
        }
        used[j] = 1;
        placed[static_cast<std::size_t>(v)] = 1;
        MujocoLink l = joint_link(jd, jd.child == u);
        l.body = v;
        l.parent = u;
        l.joint = static_cast<int>(j);
        links.push_back(l);
      }
    }
  };
  for (int b = 0; b < n; ++b) {
    const BodyDesc& bd = robot.bodies[static_cast<std::size_t>(b)];
    if (!bd.fixed) continue;
    MujocoLink l;
    l.kind = MujocoLink::kFixed;
    l.body = b;
    l.angle = bd.angle;
    l.at_parent = bd.position;
    placed[static_cast<std::size_t>(b)] = 1;
    links.push_back(l);
  }
  grow(0);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const JointDesc& jd = robot.joints[j];
    if (jd.parent != kGround || used[j]) continue;
    if (placed[static_cast<std::size_t>(jd.child)]) {
      throw SimulationError("backend mujoco: joint '" + jd.name + "' of robot '" + robot.name +
                            "' closes a loop; MuJoCo's joints build a tree");
    }
    used[j] = 1;
    placed[static_cast<std::size_t>(jd.child)] = 1;
    MujocoLink l = joint_link(jd, false);
    l.body = jd.child;
    l.joint = static_cast<int>(j);
    const std::size_t from = links.size();
    links.push_back(l);
    grow(from);
  }
  std::vector<char> is_child(static_cast<std::size_t>(n), 0);
  for (const JointDesc& jd : robot.joints) is_child[static_cast<std::size_t>(jd.child)] = 1;
  for (int pass = 0; pass < 2; ++pass) {
    for (int b = 0; b < n; ++b) {
      if (placed[static_cast<std::size_t>(b)] ||
          (pass == 0 && is_child[static_cast<std::size_t>(b)])) {
        continue;
      }
      placed[static_cast<std::size_t>(b)] = 1;
      MujocoLink l;
      l.kind = MujocoLink::kRoot;
      l.body = b;
      const std::size_t from = links.size();
      links.push_back(l);
      grow(from);
    }
  }
  return links;
}

bool is_foot(const BodyDesc& b) {
  return !b.fixed && (b.role == BodyRole::kLeftFoot || b.role == BodyRole::kRightFoot);
}

// Stands in for infinite friction (a contact's friction limit is mu times its normal force).
constexpr double kLargeFriction = 1.0e4;

// The terrain as a height field of 2 rows (constant along MuJoCo's y) and one column per
// terrain sample, continued flat at the terrain's own spacing to kGroundHalfLength on both
// sides; heights are stored normalised to [0, 1] of the range (MuJoCo's convention).
struct HeightField {
  int columns = 0;
  double first_x = 0.0, dx = 0.0, low = 0.0, range = 0.0;
  int before = 0;  // flat columns before the terrain's first sample
};
HeightField height_field(const Terrain& t) {
  HeightField h;
  h.dx = t.dx();
  h.before = static_cast<int>(std::ceil((kGroundHalfLength + t.x0()) / h.dx));
  const int after = static_cast<int>(std::ceil((kGroundHalfLength - t.x_end()) / h.dx));
  h.columns = h.before + static_cast<int>(t.size()) + after;
  h.first_x = t.x0() - h.before * h.dx;
  double lo = 0.0, hi = 0.0;
  for (double v : t.heights()) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  h.low = lo;
  h.range = hi - lo;
  return h;
}

constexpr double kHeightFieldHalfWidth = 1.0;  // m along MuJoCo's y
constexpr double kHeightFieldBase = 1.0;       // m of solid below the lowest point

}  // namespace

std::string mujoco_xml(const RobotDescription& robot, const WorldSettings& settings,
                       const MujocoOptions& o) {
  for (const BodyDesc& b : robot.bodies) {
    if (b.fixed) continue;
    const std::string problem = mass_problem(b);
    if (!problem.empty()) throw SimulationError("backend mujoco: " + problem);
  }
  const std::vector<MujocoLink> links = build_tree(robot);
  const BodyCollisions collisions(robot);
  const std::size_t body_pairs = collisions.pairs().size();
  const double dt = settings.physics_dt();
  std::ostringstream x;
  static const char* const integrators[] = {"Euler", "RK4", "implicit"};
  static const char* const solvers[] = {"PGS", "CG", "Newton"};
  static const char* const cones[] = {"pyramidal", "elliptic"};
  const std::string solimp =
      num(o.contact_dmin) + " " + num(o.contact_dmax) + " " + num(o.contact_width);
  // Anchors: as stiff as MuJoCo lets them be (it raises the time constant to 2 dt), with an
  // impedance close to 1, so a held foot gives way by micrometres (conformance.toml).
  const std::string stiff_solref = "0.0001 1";
  const std::string anchor_solref = stiff_solref;
  // Joint stops as stiff as anchors, with MuJoCo's usual impedance range.
  const std::string limit_solimp = "0.99 0.9999 0.001";
  const std::string anchor_solimp = "0.9999 0.9999 0.001";

  x << "<mujoco model=\"gaitlab\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\" boundmass=\"0\" boundinertia=\"0\""
       " balanceinertia=\"false\" settotalmass=\"-1\"/>\n"
    << "<option timestep=\"" << num(dt) << "\" gravity=\"" << point(settings.gravity)
    << "\" integrator=\"" << integrators[static_cast<int>(o.integrator)] << "\" solver=\""
    << solvers[static_cast<int>(o.solver)] << "\" cone=\"" << cones[static_cast<int>(o.cone)]
    << "\" iterations=\"" << o.iterations << "\" tolerance=\"" << num(o.tolerance)
    << "\" noslip_iterations=\"" << o.noslip_iterations << "\" impratio=\"" << num(o.impratio)
    << "\"/>\n"
    // Room for every contact of a robot on a height field (up to 50 per pair) and its rows,
    // capped: MuJoCo 2.2 allocates njmax^2 doubles (efc_AR), so 16 free bodies (120 pairs) asked
    // for 2.5 GB. A step that needs more warns (mjWARN_CNSTRFULL): a SimulationError.
    << "<size nconmax=\""
    << std::min<std::size_t>(16 * (robot.bodies.size() + body_pairs) + 100, 600) << "\" njmax=\""
    << std::min<std::size_t>(64 * (robot.bodies.size() + body_pairs) + 200, 2400) << "\"/>\n";

  x << "<asset>\n";
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    const BodyDesc& bd = robot.bodies[b];
    if (bd.shape.kind != ShapeKind::kPolygon) continue;
    x << "<mesh name=\"m" << b << "\" vertex=\"";
    const double h = 0.5 * settings.slab_depth;
    for (const Vec2& p : bd.shape.vertices) {
      x << num(p.x) << " " << num(-h) << " " << num(p.y) << " " << num(p.x) << " " << num(h) << " "
        << num(p.y) << " ";
    }
    x << "\"/>\n";
  }
  if (!settings.terrain.flat()) {
    const HeightField h = height_field(settings.terrain);
    x << "<hfield name=\"terrain\" nrow=\"2\" ncol=\"" << h.columns << "\" size=\""
      << num(0.5 * h.dx * (h.columns - 1)) << " " << num(kHeightFieldHalfWidth) << " "
      << num(h.range) << " " << num(kHeightFieldBase) << "\"/>\n";
  }
  x << "</asset>\n<worldbody>\n";
  if (settings.terrain.flat()) {
    x << "<geom name=\"ground\" type=\"plane\" size=\"" << num(kGroundHalfLength)
      << " 1 1\" pos=\"0 0 " << num(settings.ground_height)
      << "\" contype=\"0\" conaffinity=\"0\"/>\n";
  } else {
    const HeightField h = height_field(settings.terrain);
    const double center = h.first_x + 0.5 * h.dx * (h.columns - 1);
    x << "<geom name=\"ground\" type=\"hfield\" hfield=\"terrain\" pos=\"" << num(center) << " 0 "
      << num(settings.ground_height + h.low) << "\" contype=\"0\" conaffinity=\"0\"/>\n";
  }
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    if (!is_foot(robot.bodies[b])) continue;
    x << "<site name=\"aw" << b << "\" pos=\"" << num(kAnchorLever) << " 0 0\"/>\n";
  }

  // The bodies, nested: children of each link right after it, inside its element.
  std::vector<std::vector<std::size_t>> children(links.size());
  std::vector<int> link_of_body(robot.bodies.size(), -1);
  for (std::size_t i = 0; i < links.size(); ++i) {
    link_of_body[static_cast<std::size_t>(links[i].body)] = static_cast<int>(i);
    if (links[i].parent >= 0) {
      children[static_cast<std::size_t>(link_of_body[static_cast<std::size_t>(links[i].parent)])]
          .push_back(i);
    }
  }
  const std::string geom_flags = "contype=\"0\" conaffinity=\"0\"";
  auto emit = [&](auto& self, std::size_t i) -> void {
    const MujocoLink& l = links[i];
    const BodyDesc& bd = robot.bodies[static_cast<std::size_t>(l.body)];
    Vec2 pos{0.0, 0.0};
    double angle = 0.0;
    Vec2 hinge_at{0.0, 0.0};
    if (l.kind == MujocoLink::kFixed) {
      pos = bd.position;
      angle = bd.angle;
    } else if (l.kind == MujocoLink::kHinge || l.kind == MujocoLink::kSlide) {
      // The parent frame is the parent body's, a fixed body's or the world's.
      hinge_at = l.at_body;
      pos = l.at_parent - rotate(hinge_at, l.rho);
      angle = l.rho;
    }
    x << "<body name=\"" << named("b", static_cast<std::size_t>(l.body)) << "\" pos=\""
      << point(pos) << "\" axisangle=\"" << rotation(angle) << "\">\n";
    if (!bd.fixed) {
      x << "<inertial pos=\"" << point(bd.mass.center) << "\" mass=\"" << num(bd.mass.mass)
        << "\" diaginertia=\"" << num(bd.mass.inertia) << " " << num(bd.mass.inertia) << " "
        << num(bd.mass.inertia) << "\"/>\n";
    }
    if (l.kind == MujocoLink::kRoot) {
      const std::string n = std::to_string(l.body);
      x << "<joint name=\"rx" << n << "\" type=\"slide\" axis=\"1 0 0\" limited=\"false\"/>\n"
        << "<joint name=\"rz" << n << "\" type=\"slide\" axis=\"0 0 1\" limited=\"false\"/>\n"
        << "<joint name=\"ra" << n << "\" type=\"hinge\" axis=\"0 -1 0\" limited=\"false\"/>\n";
    } else if (l.kind == MujocoLink::kHinge || l.kind == MujocoLink::kSlide) {
      const JointDesc& jd = robot.joints[static_cast<std::size_t>(l.joint)];
      const bool hinge = l.kind == MujocoLink::kHinge;
      x << "<joint name=\"j" << l.joint << "\" type=\"" << (hinge ? "hinge" : "slide")
        << "\" pos=\"" << point(hinge_at) << "\" axis=\""
        << (hinge ? (l.sign < 0.0 ? "0 1 0" : "0 -1 0") : point(l.axis_body)) << "\"";
      if (jd.limited) {
        x << " limited=\"true\" range=\"" << num(jd.lower) << " " << num(jd.upper)
          << "\" solreflimit=\"" << stiff_solref << "\" solimplimit=\"" << limit_solimp << "\"";
      } else {
        x << " limited=\"false\"";
      }
      x << "/>\n";
    }
    const Shape& s = bd.shape;
    x << "<geom name=\"g" << l.body << "\" " << geom_flags << " ";
    switch (s.kind) {
      case ShapeKind::kBox:
        x << "type=\"box\" size=\"" << num(s.half_extents.x) << " "
          << num(0.5 * settings.slab_depth) << " " << num(s.half_extents.y) << "\"";
        break;
      case ShapeKind::kCircle:
        x << "type=\"sphere\" size=\"" << num(s.radius) << "\"";
        break;
      case ShapeKind::kCapsule:
        x << "type=\"capsule\" size=\"" << num(s.radius) << "\" fromto=\""
          << point({-s.half_length, 0.0}) << " " << point({s.half_length, 0.0}) << "\"";
        break;
      case ShapeKind::kPolygon:
        x << "type=\"mesh\" mesh=\"m" << l.body << "\"";
        break;
    }
    x << "/>\n";
    if (is_foot(bd)) x << "<site name=\"af" << l.body << "\"/>\n";
    for (std::size_t c : children[i]) self(self, c);
    x << "</body>\n";
  };
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].parent < 0) emit(emit, i);
  }
  x << "</worldbody>\n<contact>\n";
  // Only robot-ground contacts (the robot's own parts never collide), each pair with the mixed
  // friction; solref is the restitution-free one, a bouncing contact's is set while stepping.
  // The pair of body a's geom with the ground (b < 0) or, named "pA_B", with body b's.
  const auto pair = [&](int a, int b, const ContactMix& mix) {
    const double mu = std::isinf(mix.friction) ? kLargeFriction : mix.friction;
    x << "<pair ";
    if (b >= 0) x << "name=\"p" << a << "_" << b << "\" ";
    x << "geom1=\"g" << a << "\" geom2=\"";
    if (b >= 0) {
      x << "g" << b;
    } else {
      x << "ground";
    }
    x << "\" condim=\"3\" friction=\"" << num(mu) << " " << num(mu) << " 0 0 0\" solref=\""
      << num(o.contact_timeconst) << " " << num(o.contact_dampratio) << "\" solimp=\"" << solimp
      << "\"/>\n";
  };
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    if (!robot.bodies[b].fixed)
      pair(static_cast<int>(b), -1, ground_contact(robot.bodies[b], settings));
  }
  // Between bodies that collide (a robot's parts never do), with the two bodies' mix.
  for (const auto& [a, b] : collisions.pairs()) pair(a, b, collisions.mix(a, b));
  x << "</contact>\n<tendon>\n";
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    if (!is_foot(robot.bodies[b])) continue;
    x << "<spatial name=\"at" << b << "\" frictionloss=\"0\" solreffriction=\"" << anchor_solref
      << "\" solimpfriction=\"" << anchor_solimp << "\"><site site=\"af" << b
      << "\"/><site site=\"aw" << b << "\"/></spatial>\n";
  }
  x << "</tendon>\n<equality>\n";
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    if (!is_foot(robot.bodies[b])) continue;
    x << "<tendon name=\"ae" << b << "\" tendon1=\"at" << b
      << "\" active=\"false\" polycoef=\"0 0 0 0 0\" solref=\"" << anchor_solref << "\" solimp=\""
      << anchor_solimp << "\"/>\n";
  }
  x << "</equality>\n</mujoco>\n";
  return x.str();
}

ModelPtr compile_mujoco_model(const std::string& xml, const WorldSettings& settings) {
  // MuJoCo's XML loader keeps a process-wide model while it parses: one load at a time.
  static std::mutex loading;
  const std::lock_guard<std::mutex> lock(loading);
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "gaitlab.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw SimulationError("backend mujoco: could not make the in-memory MJCF file");
  }
  const int file = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  std::array<char, 1000> error{};
  ModelPtr m(mj_loadXML(name, vfs.get(), error.data(), static_cast<int>(error.size())));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) {
    throw SimulationError("backend mujoco: the generated model does not compile: " +
                          std::string(error.data()));
  }
  if (!settings.terrain.flat()) {
    const HeightField h = height_field(settings.terrain);
    const Terrain& t = settings.terrain;
    float* data = m->hfield_data + m->hfield_adr[0];
    for (int c = 0; c < h.columns; ++c) {
      const int i = c - h.before;
      const double v =
          i >= 0 && i < static_cast<int>(t.size()) ? t.heights()[static_cast<std::size_t>(i)] : 0.0;
      const auto z = static_cast<float>(h.range > 0.0 ? (v - h.low) / h.range : 0.0);
      data[c] = z;              // row 0
      data[h.columns + c] = z;  // row 1
    }
  }
  return m;
}

MujocoLayout mujoco_layout(const RobotDescription& robot, const mjModel& m) {
  MujocoLayout out;
  out.links = build_tree(robot);
  const std::size_t n = robot.bodies.size();
  out.body_id.assign(n, -1);
  out.pair_of_body.assign(n, -1);
  out.anchors.assign(n, MujocoAnchor{});
  out.joint_qpos.assign(robot.joints.size(), -1);
  out.joint_dof.assign(robot.joints.size(), -1);
  auto id = [&](mjtObj type, const char* prefix, auto index) {
    return mj_name2id(&m, type, named(prefix, static_cast<std::size_t>(index)).c_str());
  };
  out.ground_geom = mj_name2id(&m, mjOBJ_GEOM, "ground");
  for (std::size_t b = 0; b < n; ++b) {
    out.body_id[b] = id(mjOBJ_BODY, "b", b);
    if (is_foot(robot.bodies[b])) {
      MujocoAnchor& a = out.anchors[b];
      a.foot_site = id(mjOBJ_SITE, "af", b);
      a.world_site = id(mjOBJ_SITE, "aw", b);
      a.tendon = id(mjOBJ_TENDON, "at", b);
      a.equality = id(mjOBJ_EQUALITY, "ae", b);
    }
  }
  out.geom_of_body.assign(n, -1);
  for (std::size_t b = 0; b < n; ++b) out.geom_of_body[b] = id(mjOBJ_GEOM, "g", b);
  // The compiler may put either geom first in a pair.
  for (int p = 0; p < m.npair; ++p) {
    if (m.pair_geom1[p] != out.ground_geom && m.pair_geom2[p] != out.ground_geom) continue;
    const int geom = m.pair_geom1[p] == out.ground_geom ? m.pair_geom2[p] : m.pair_geom1[p];
    for (std::size_t b = 0; b < n; ++b) {
      if (out.geom_of_body[b] == geom) out.pair_of_body[b] = p;
    }
  }
  const BodyCollisions collisions(robot);
  for (const auto& [a, b] : collisions.pairs()) {
    std::array<char, 32> name{};
    std::snprintf(name.data(), name.size(), "p%d_%d", a, b);
    out.body_pairs.push_back({mj_name2id(&m, mjOBJ_PAIR, name.data()), a, b});
  }
  for (MujocoLink& l : out.links) {
    if (l.kind == MujocoLink::kRoot) {
      const int j = id(mjOBJ_JOINT, "rx", l.body);
      l.qpos = m.jnt_qposadr[j];
      l.dof = m.jnt_dofadr[j];
    } else if (l.kind == MujocoLink::kHinge || l.kind == MujocoLink::kSlide) {
      const int j = id(mjOBJ_JOINT, "j", l.joint);
      l.qpos = m.jnt_qposadr[j];
      l.dof = m.jnt_dofadr[j];
      out.joint_qpos[static_cast<std::size_t>(l.joint)] = l.qpos;
      out.joint_dof[static_cast<std::size_t>(l.joint)] = l.dof;
      const JointDesc& jd = robot.joints[static_cast<std::size_t>(l.joint)];
      if (jd.limited) out.stops.push_back({j, l.qpos, l.dof, jd.lower, jd.upper});
    }
  }
  return out;
}

namespace {
// A body's origin as a PlanarFrame (a fixed body at rest where the description puts it).
PlanarFrame origin_frame(const RobotDescription& robot, int body, const BodyState& s) {
  const BodyDesc& bd = robot.bodies[static_cast<std::size_t>(body)];
  if (bd.fixed) return PlanarFrame{bd.position, bd.angle, {}, 0.0};
  return PlanarFrame{{s.x, s.y}, s.angle, {s.vx, s.vy}, s.omega};
}
}  // namespace

void set_mujoco_pose(const RobotDescription& robot, const MujocoLayout& layout, const mjModel& m,
                     mjData& d, std::span<const BodyState> initial) {
  mj_resetData(&m, &d);
  auto pose = [&](int b) {
    if (!initial.empty()) return initial[static_cast<std::size_t>(b)];
    const BodyDesc& bd = robot.bodies[static_cast<std::size_t>(b)];
    BodyState s;
    s.x = bd.position.x;
    s.y = bd.position.y;
    s.angle = bd.angle;
    return s;
  };
  for (const MujocoLink& l : layout.links) {
    const BodyState s = pose(l.body);
    if (l.kind == MujocoLink::kRoot) {
      d.qpos[l.qpos] = s.x;
      d.qpos[l.qpos + 1] = s.y;
      d.qpos[l.qpos + 2] = s.angle;
      d.qvel[l.dof] = s.vx;
      d.qvel[l.dof + 1] = s.vy;
      d.qvel[l.dof + 2] = s.omega;
    } else if (l.kind == MujocoLink::kHinge) {
      const JointDesc& jd = robot.joints[static_cast<std::size_t>(l.joint)];
      double parent_angle = 0.0, parent_omega = 0.0;
      if (jd.parent != kGround) {
        const BodyState p = pose(jd.parent);
        parent_angle = robot.bodies[static_cast<std::size_t>(jd.parent)].fixed
                           ? robot.bodies[static_cast<std::size_t>(jd.parent)].angle
                           : p.angle;
        parent_omega = robot.bodies[static_cast<std::size_t>(jd.parent)].fixed ? 0.0 : p.omega;
      }
      const BodyState c = pose(jd.child);
      d.qpos[l.qpos] = c.angle - parent_angle - jd.reference_angle;
      d.qvel[l.dof] = c.omega - parent_omega;
    } else if (l.kind == MujocoLink::kSlide) {
      const JointDesc& jd = robot.joints[static_cast<std::size_t>(l.joint)];
      PlanarFrame parent;
      if (jd.parent != kGround) parent = origin_frame(robot, jd.parent, pose(jd.parent));
      const JointState q =
          prismatic_state(jd, parent, jd.local_anchor_parent,
                          origin_frame(robot, jd.child, pose(jd.child)), jd.local_anchor_child);
      d.qpos[l.qpos] = q.angle;
      d.qvel[l.dof] = q.rate;
    }
  }
}

void planar_state(const MujocoLayout& layout, const mjData& d, std::span<double> angle,
                  std::span<double> omega, std::span<Vec2> position, std::span<Vec2> velocity) {
  for (const MujocoLink& l : layout.links) {
    const auto b = static_cast<std::size_t>(l.body);
    switch (l.kind) {
      case MujocoLink::kFixed:
        angle[b] = l.angle;
        omega[b] = 0.0;
        position[b] = l.at_parent;
        velocity[b] = {0.0, 0.0};
        break;
      case MujocoLink::kRoot:
        angle[b] = d.qpos[l.qpos + 2];
        omega[b] = d.qvel[l.dof + 2];
        position[b] = {d.qpos[l.qpos], d.qpos[l.qpos + 1]};
        velocity[b] = {d.qvel[l.dof], d.qvel[l.dof + 1]};  // the slides move the origin
        break;
      case MujocoLink::kHinge: {
        // The anchor's position and velocity from the parent's (or the world's), then the
        // origin's.
        Vec2 anchor = l.at_parent, anchor_velocity{0.0, 0.0};
        double parent_angle = 0.0, parent_omega = 0.0;
        if (l.parent >= 0) {
          const auto p = static_cast<std::size_t>(l.parent);
          parent_angle = angle[p];
          parent_omega = omega[p];
          const Vec2 r = rotate(l.at_parent, parent_angle);
          anchor = position[p] + r;
          anchor_velocity = velocity[p] + Vec2{-parent_omega * r.y, parent_omega * r.x};
        }
        angle[b] = parent_angle + l.rho + l.sign * d.qpos[l.qpos];
        omega[b] = parent_omega + l.sign * d.qvel[l.dof];
        const Vec2 r = rotate(l.at_body, angle[b]);  // from the origin to the anchor
        position[b] = anchor - r;
        velocity[b] = anchor_velocity + Vec2{omega[b] * r.y, -omega[b] * r.x};
        break;
      }
      case MujocoLink::kSlide: {
        // The parent's anchor, moved qpos along the axis as the parent holds it; no turn of
        // its own.
        double parent_angle = 0.0, parent_omega = 0.0;
        Vec2 base{0.0, 0.0}, base_velocity{0.0, 0.0};
        if (l.parent >= 0) {
          const auto p = static_cast<std::size_t>(l.parent);
          parent_angle = angle[p];
          parent_omega = omega[p];
          base = position[p];
          base_velocity = velocity[p];
        }
        const double q = d.qpos[l.qpos], qd = d.qvel[l.dof];
        const Vec2 axis = rotate(l.axis_parent, parent_angle);
        const Vec2 arm = rotate(l.at_parent, parent_angle) + q * axis;  // parent origin -> anchor
        const Vec2 anchor = base + arm;
        const Vec2 anchor_velocity =
            base_velocity + Vec2{-parent_omega * arm.y, parent_omega * arm.x} + qd * axis;
        angle[b] = parent_angle + l.rho;
        omega[b] = parent_omega;
        const Vec2 r = rotate(l.at_body, angle[b]);  // from the origin to the anchor
        position[b] = anchor - r;
        velocity[b] = anchor_velocity + Vec2{omega[b] * r.y, -omega[b] * r.x};
        break;
      }
    }
  }
}

// How far inside the current angle an early stop is put: MuJoCo's limit is active only when
// the joint is strictly past it.
constexpr double kEarlyStopInset = 1.0e-9;

void engage_stops_early(const MujocoLayout& layout, mjModel& m, const mjData& d, double dt) {
  for (const MujocoStop& s : layout.stops) {
    const double angle = d.qpos[s.qpos];
    mjtNum* range = m.jnt_range + 2 * s.joint;
    switch (stop_reached_within_step(angle, d.qvel[s.dof], dt, s.lower, s.upper)) {
      case StopToEngage::kUpper:
        range[1] = angle - kEarlyStopInset;
        break;
      case StopToEngage::kLower:
        range[0] = angle + kEarlyStopInset;
        break;
      case StopToEngage::kNone:
        break;
    }
  }
}

void restore_stops(const MujocoLayout& layout, mjModel& m) {
  for (const MujocoStop& s : layout.stops) {
    m.jnt_range[2 * s.joint] = s.lower;
    m.jnt_range[2 * s.joint + 1] = s.upper;
  }
}

double dampratio_for_restitution(double e) {
  if (e <= 0.0 || e >= 1.0) return 0.0;
  // The contact in MuJoCo's units of its time constant: penetration r'' = -2 z r' - r (the
  // spring-damper solref asks for, natural frequency 1), entered at r' = 1; it lets go when its
  // force 2 z r' + r would pull, at the speed -r' that is the restitution. Semi-implicit Euler at
  // 1e-4 of the period; bisection on z, restitution falls with it.
  auto restitution = [](double z) {
    double r = 0.0, v = 1.0;
    const double h = 1e-4;
    for (int i = 0; i < 10000000; ++i) {
      v += h * (-2.0 * z * v - r);
      r += h * v;
      if (2.0 * z * v + r <= 0.0 || r <= 0.0) break;
    }
    return -v;
  };
  double lo = 0.0, hi = 50.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace gaitlab
