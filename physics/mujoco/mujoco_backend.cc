// The MuJoCo 2.2.2 backend: the description as an MJCF model, compiled in memory (mujoco_model.h).
//
// Planarity: as in MuJoCo's own walker2d, by the joints, not by constraints. The description's
// plane x-y is MuJoCo's x-z (y up is MuJoCo's z up) and counter-clockwise is a rotation about
// MuJoCo's -y. The bodies joined by joints form one kinematic tree: its root has a slide along
// x, a slide along z and a hinge about -y at its origin (qpos = x, y, angle of the body origin),
// each other body a hinge about -y at the joint's anchor whose qpos is the joint angle itself
// (child - parent - reference), its limits the joint's range. Nothing can leave the plane (z
// and tilt are 0 by construction) and no joint can come apart (joint separation is 0): what
// MuJoCo does to a walker is in its contacts. A joint that would close a loop is refused.
//
// Bodies: frame at the description's body origin, the inertial frame at its centre of mass with
// exactly its mass, and its moment of inertia on all three axes (only the one about y can act;
// isotropic has no gyroscopic term). The compiler is told not to derive anything from the
// geoms. Shapes: box -> box of depth slab_depth, circle -> sphere, capsule -> capsule along x,
// polygon -> a convex mesh extruded to slab_depth (as the sphere and capsule meet a flat ground
// on their 2D outline, see bullet_backend.cc).
//
// Contacts: as explicit contact pairs (every geom has contype = conaffinity = 0), each with the
// friction mix_friction gives (infinite: 1e4) and condim 3 on MuJoCo's cone (mujoco.cone):
// every body with the ground, and one pair per two bodies that collide (BodyCollisions,
// physics/engine_rules.h: a robot's parts never do, so its model is what it always was), mixed
// from the two bodies; a fixed body's geom is welded to the world and meets moving ones like
// any other. Contacts of the ground pairs are State::contacts, the others body_contacts. Flat
// ground is a plane; terrain a height field of one column per terrain sample, flat to
// kGroundHalfLength on both sides. MuJoCo's contacts are soft: a spring-damper of time constant
// mujoco.contact_timeconst and damping ratio mujoco.contact_dampratio reached with impedance
// solimp; bodies rest slightly sunk (conformance.toml has the figures).
//
// Restitution, which MuJoCo has no coefficient for, is the contact's damping ratio: a contact
// of restitution e (mix_restitution) gets, while it bounces, the spring-damper of natural
// frequency w = 1 / mujoco.restitution_timeconst and damping ratio z(e), z the ratio at which
// the spring-damper, entered at speed v and let go as soon as it would pull (MuJoCo's contact
// force is never negative), leaves at e v (dampratio_for_restitution; e = 0.5 -> z = 0.255; the
// linear oscillator's exp(-z pi / sqrt(1 - z^2)), which forgets the letting go, would give
// 0.215, which bounces at 0.55: a rebound 21% too high). It is given in solref's direct form
// (-w^2, -2 z w), not as (timeconst, dampratio): in that form MuJoCo's stiffness is
// 1 / (dmax timeconst dampratio)^2, so the spring stiffens as z falls, beyond what the step can
// resolve near e = 1 and infinitely at e = 1 (z = 0), where the ball did not bounce at all
// (bench-physics bounce: e = 1 gave no rebound, e = 0.75 28% short). Measured
// (conformance.toml, bench-physics bounce) with w = 200 /s (0.005 s, a period of 15 steps of
// 1/480 s). The
// threshold (WorldSettings::restitution_threshold): the choice is made while the body is off
// the ground, from its centre of mass' downward speed before the step; slower than the
// threshold, it gets the restitution-free solref. Between two bodies, while they do not touch,
// from the speed of one centre of mass relative to the other (the normal is not known before
// they meet; a body falling onto another, as the threshold is meant for, approaches along it).
//
// Joint stops: MuJoCo's limits with its stiffest solref (2 dt), engaged one step early as on
// ODE and Bullet (engage_stops_early, mujoco_model.h).
//
// Foot anchors: for each foot (role left or right foot) a spatial tendon from a site on the
// foot to a site on the world kAnchorLever = 1000 m ahead at the same height; add_anchor puts
// the foot's site at the anchor point and the world's level with it, and switches on a tendon
// equality at the current length (unlimited force) or the tendon's friction loss of max_force
// (limited: it holds up to max_force and a harder pushed foot slides, resisted by max_force, and
// is held where it is, not pulled back). The tendon's length measures the pin's horizontal
// motion; the pin's rise dz changes it by dz^2 / 2000 m and tilts its pull by dz / 1000 m, so
// vertical motion and rotation stay free. Both are model fields, switched between steps; each
// world has its own copy of the model.
//
// Errors: MuJoCo's warnings (d->warning: bad qpos, qvel or qacc, a full contact or constraint
// list, a singular inertia) end the episode as a SimulationError naming the warning and the
// time, as a non-finite value does on the other engines; MuJoCo's own printing of them is
// switched off once per process.
//
// Determinism: one mjModel and mjData per world; a reset copies the compiled model (recompiled
// only when the MJCF text changes) and resets the data.
#include "physics/mujoco/mujoco_backend.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <utility>
#include <vector>

#include "physics/engine_messages.h"
#include "physics/engine_rules.h"
#include "physics/error.h"
#include "physics/mujoco/mujoco_model.h"
#include "physics/mujoco/mujoco_options.h"

namespace gaitlab {

namespace {

const char* warning_name(int i) {
  static const char* const names[mjNWARNING] = {"(near) singular inertia matrix",
                                                "too many contacts",
                                                "too many constraints",
                                                "too many visual geoms",
                                                "bad number in qpos",
                                                "bad number in qvel",
                                                "bad number in qacc",
                                                "bad number in ctrl"};
  return names[i];
}

// MuJoCo prints each warning to stdout and to MUJOCO_LOG.TXT by default; gaitlab counts its text
// in the episode's engine messages (mju_user_warning) and ends the episode from d->warning.
// Its errors (mju_error: an arena or stack that is too small, an internal inconsistency) print
// and exit the process by default; gaitlab's handler throws instead, so that the caller gets a
// SimulationError like any other engine failure (MuJoCo documents that the handler must not
// return; its C code is built with unwind tables, so the exception passes through it).
void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = [](const char* text) { report_engine_message("MuJoCo", text); };
    mju_user_error = [](const char* message) {
      throw SimulationError(std::string("backend mujoco: MuJoCo error: ") + message);
    };
  });
}

// A contact pair whose body bounces, and its solref while it bounces.
struct Bounce {
  int pair = 0;
  int body = 0;  // MuJoCo body id
  int geom = 0;  // and its geom
  std::array<mjtNum, mjNREF> bouncing{};
  int other_body = -1;  // a pair of two bodies: the other's MuJoCo body id (-1: the ground)
  int other_geom = -1;  // and its geom
};

class MujocoBackend final : public PhysicsBackend {
 public:
  MujocoBackend() { install_mujoco_handlers(); }

 private:
  std::string_view DoName() const override { return "mujoco"; }
  Capabilities DoCapabilities() const override {
    Capabilities c;
    c.three_dimensional = true;
    c.foot_anchoring = true;
    c.terrain = true;
    return c;
  }
  void DoReset(const RobotDescription& robot, const WorldSettings& settings,
               std::span<const BodyState> initial) override;
  void DoReadJoints(std::span<JointState> out) const override;
  void DoStep(std::span<const double> torques, double dt) override;
  void DoReadState(State& out) const override;
  void DoSetExternalForce(int body, Vec2 force) override {
    mjtNum* f = d_->xfrc_applied + 6 * layout_.body_id[static_cast<std::size_t>(body)];
    f[0] = force.x;
    f[2] = force.y;
  }
  void DoAddAnchor(int body, Vec2 ground_point) override;
  void DoRemoveAnchor(int body) override;
  double DoAnchorForce(int body) const override;

  void add_bounces(const RobotDescription& robot, const WorldSettings& settings);
  void choose_bounces();
  bool bounces(const Bounce& b) const;
  bool touching(int geom_a, int geom_b) const;
  void check_warnings() const;
  double restitution_dampratio(double e);
  std::array<mjtNum, mjNREF> bouncing_solref(double e);

  const RobotDescription* robot_ = nullptr;
  MujocoOptions options_;
  std::string xml_;    // of the compiled model
  ModelPtr compiled_;  // as compiled, never stepped
  ModelPtr m_;         // this episode's copy, which anchors and bounces change
  DataPtr d_;
  MujocoLayout layout_;
  std::vector<int> body_of_id_;  // MuJoCo body id -> description body (-1: the world)
  std::vector<Bounce> bounces_;
  std::vector<char> geom_touches_;  // scratch: per geom, in contact after the last step
  std::vector<std::pair<double, double>> dampratios_;  // restitution -> its damping ratio
  mutable std::vector<double> angle_, omega_;          // scratch of read_state
  mutable std::vector<Vec2> position_, velocity_;      // of the body origins, scratch of read_state
  double anchor_max_force_ = 0.0;
  double threshold_ = 0.0;
  int warnings_ = 0;  // MuJoCo warnings counted so far (all of them end the episode)
};

double MujocoBackend::restitution_dampratio(double e) {
  for (const auto& [known, z] : dampratios_) {
    if (known == e) return z;
  }
  dampratios_.emplace_back(e, dampratio_for_restitution(e));
  return dampratios_.back().second;
}

// solref's direct form (-stiffness, -damping) of a contact of restitution e while it bounces:
// natural frequency 1 / restitution_timeconst whatever the damping ratio (header comment).
std::array<mjtNum, mjNREF> MujocoBackend::bouncing_solref(double e) {
  const double omega = 1.0 / options_.restitution_timeconst;
  return {-omega * omega, -2.0 * restitution_dampratio(e) * omega};
}

void MujocoBackend::DoReset(const RobotDescription& robot, const WorldSettings& settings,
                            std::span<const BodyState> initial) {
  robot_ = &robot;
  options_ = engine_options(mujoco_option_schema(), settings);
  std::string xml = mujoco_xml(robot, settings, options_);
  if (compiled_ == nullptr || xml != xml_) {
    d_.reset();
    m_.reset();
    compiled_ = compile_mujoco_model(xml, settings);
    xml_ = std::move(xml);
  }
  layout_ = mujoco_layout(robot, *compiled_);
  if (m_ == nullptr) {
    m_.reset(mj_copyModel(nullptr, compiled_.get()));
    d_.reset(mj_makeData(m_.get()));
  } else {
    mj_copyModel(m_.get(), compiled_.get());  // same sizes: undoes the last episode's changes
  }
  mjModel& m = *m_;
  set_mujoco_pose(robot, layout_, m, *d_, initial);

  body_of_id_.assign(static_cast<std::size_t>(m.nbody), -1);
  for (std::size_t b = 0; b < layout_.body_id.size(); ++b) {
    body_of_id_[static_cast<std::size_t>(layout_.body_id[b])] = static_cast<int>(b);
  }
  add_bounces(robot, settings);
  geom_touches_.assign(static_cast<std::size_t>(m.ngeom), 0);
  angle_.assign(robot.bodies.size(), 0.0);
  omega_.assign(robot.bodies.size(), 0.0);
  position_.assign(robot.bodies.size(), Vec2{});
  velocity_.assign(robot.bodies.size(), Vec2{});
  anchor_max_force_ = settings.anchoring.max_force;
  threshold_ = settings.restitution_threshold;
  warnings_ = 0;
  mj_forward(&m, d_.get());  // positions, velocities and contacts of the initial state
  check_warnings();
}

// The contact pairs that bounce: with the ground, then between bodies.
void MujocoBackend::add_bounces(const RobotDescription& robot, const WorldSettings& settings) {
  bounces_.clear();
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    const double e = ground_contact(robot.bodies[b], settings).restitution;
    if (e <= 0.0 || layout_.pair_of_body[b] < 0) continue;
    bounces_.push_back(
        {layout_.pair_of_body[b], layout_.body_id[b], layout_.geom_of_body[b], bouncing_solref(e)});
  }
  for (const MujocoLayout::BodyPair& p : layout_.body_pairs) {
    const auto a = static_cast<std::size_t>(p.body_a), b = static_cast<std::size_t>(p.body_b);
    const double e = body_contact(robot.bodies[a], robot.bodies[b]).restitution;
    if (e <= 0.0) continue;
    bounces_.push_back({p.pair, layout_.body_id[a], layout_.geom_of_body[a], bouncing_solref(e),
                        layout_.body_id[b], layout_.geom_of_body[b]});
  }
}

void MujocoBackend::check_warnings() const {
  int count = 0;
  for (int i = 0; i < mjNWARNING; ++i) count += d_->warning[i].number;
  if (count == warnings_) return;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d_->warning[i].number == 0) continue;
    throw SimulationError("backend mujoco: robot '" + robot_->name + "' at t = " +
                          std::to_string(time()) + " s: MuJoCo warns: " + warning_name(i) +
                          " (info " + std::to_string(d_->warning[i].lastinfo) + ")");
  }
}

// A bouncing contact's damping ratio is chosen while its body is off the ground: by its centre
// of mass' downward speed in the state the last step started from (d->cvel is computed before
// MuJoCo integrates), against the restitution threshold. A body touching keeps its choice; so
// does a pair of bodies touching each other.
void MujocoBackend::choose_bounces() {
  const mjData& d = *d_;
  for (int i = 0; i < d.ncon; ++i) {
    geom_touches_[static_cast<std::size_t>(d.contact[i].geom1)] = 1;
    geom_touches_[static_cast<std::size_t>(d.contact[i].geom2)] = 1;
  }
  for (const Bounce& b : bounces_) {
    if (b.other_body < 0 ? geom_touches_[static_cast<std::size_t>(b.geom)] != 0
                         : touching(b.geom, b.other_geom)) {
      continue;
    }
    mjtNum* solref = m_->pair_solref + mjNREF * b.pair;
    const bool bouncing = bounces(b);
    solref[0] = bouncing ? b.bouncing[0] : options_.contact_timeconst;
    solref[1] = bouncing ? b.bouncing[1] : options_.contact_dampratio;
  }
  for (int i = 0; i < d.ncon; ++i) {
    geom_touches_[static_cast<std::size_t>(d.contact[i].geom1)] = 0;
    geom_touches_[static_cast<std::size_t>(d.contact[i].geom2)] = 0;
  }
}

// Whether the pair approaches at the restitution threshold or faster (see the header comment).
bool MujocoBackend::bounces(const Bounce& b) const {
  mjtNum v[6];
  mj_objectVelocity(m_.get(), d_.get(), mjOBJ_BODY, b.body, v, 0);
  if (b.other_body < 0) return -v[5] >= threshold_;
  mjtNum w[6];
  mj_objectVelocity(m_.get(), d_.get(), mjOBJ_BODY, b.other_body, w, 0);
  return std::hypot(v[3] - w[3], v[5] - w[5]) >= threshold_;
}

bool MujocoBackend::touching(int geom_a, int geom_b) const {
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if ((c.geom1 == geom_a && c.geom2 == geom_b) || (c.geom1 == geom_b && c.geom2 == geom_a)) {
      return true;
    }
  }
  return false;
}

void MujocoBackend::DoStep(std::span<const double> torques, double dt) {
  mjModel& m = *m_;
  mjData& d = *d_;
  m.opt.timestep = dt;
  for (std::size_t j = 0; j < torques.size(); ++j) {
    d.qfrc_applied[layout_.joint_dof[j]] = torques[j];
  }
  if (!bounces_.empty()) choose_bounces();
  engage_stops_early(layout_, m, d, dt);
  mj_step(&m, &d);
  restore_stops(layout_, m);
  check_warnings();
}

void MujocoBackend::DoReadJoints(std::span<JointState> out) const {
  const mjData& d = *d_;
  for (std::size_t j = 0; j < out.size(); ++j) {
    out[j].angle = d.qpos[layout_.joint_qpos[j]];
    out[j].rate = d.qvel[layout_.joint_dof[j]];
  }
}

void MujocoBackend::DoReadState(State& out) const {
  const mjModel& m = *m_;
  const mjData& d = *d_;
  // Not MuJoCo's own xpos and cvel: after mj_step those are of the state the step started from,
  // and bringing them up to date (mj_kinematics, mj_comPos, mj_comVel) made gaitlab 5-13%
  // slower than the bare loop in the throughput scene. MuJoCo's joints hold every body in the
  // plane: z and tilt are 0 by construction.
  planar_state(layout_, d, angle_, omega_, position_, velocity_);
  const std::size_t n = layout_.body_id.size();
  out.bodies.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    BodyState& s = out.bodies[b];
    s.x = position_[b].x;
    s.y = position_[b].y;
    s.z = 0.0;
    s.angle = angle_[b];
    s.vx = velocity_[b].x;
    s.vy = velocity_[b].y;
    s.omega = omega_[b];
    s.tilt = 0.0;
  }
  out.joints.resize(layout_.joint_qpos.size());
  DoReadJoints(out.joints);
  out.contacts.clear();
  out.body_contacts.clear();
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    mjtNum f[6];
    mj_contactForce(&m, &d, i, f);
    const Vec2 point{c.pos[0], c.pos[2]};
    const double force = std::max<mjtNum>(0.0, f[0]);
    const auto body_of_geom = [&](int geom) {
      return body_of_id_[static_cast<std::size_t>(m.geom_bodyid[geom])];
    };
    if (c.geom1 != layout_.ground_geom && c.geom2 != layout_.ground_geom) {
      const int a = body_of_geom(c.geom1), b = body_of_geom(c.geom2);
      out.body_contacts.push_back({std::min(a, b), std::max(a, b), point, force});
      continue;
    }
    const int geom = c.geom1 == layout_.ground_geom ? c.geom2 : c.geom1;
    out.contacts.push_back({body_of_geom(geom), point, force});
  }
}

void MujocoBackend::DoAddAnchor(int body, Vec2 p) {
  const MujocoAnchor& a = layout_.anchors[static_cast<std::size_t>(body)];
  if (a.tendon < 0) {
    throw SimulationError("backend mujoco: body '" +
                          robot_->bodies[static_cast<std::size_t>(body)].name + "' of robot '" +
                          robot_->name +
                          "' is not a foot; anchors are made for bodies of role left_foot or "
                          "right_foot");
  }
  mjModel& m = *m_;
  mjData& d = *d_;
  mj_kinematics(&m, &d);
  const int id = layout_.body_id[static_cast<std::size_t>(body)];
  const mjtNum world[3] = {p.x, 0.0, p.y};
  mjtNum rel[3];
  mju_sub3(rel, world, d.xpos + 3 * id);
  mju_rotVecMatT(m.site_pos + 3 * a.foot_site, rel, d.xmat + 9 * id);
  mjtNum* far = m.site_pos + 3 * a.world_site;
  far[0] = p.x + kAnchorLever;
  far[1] = 0.0;
  far[2] = p.y;
  mj_kinematics(&m, &d);
  if (std::isfinite(anchor_max_force_)) {
    m.tendon_frictionloss[a.tendon] = anchor_max_force_;
  } else {
    const double length = mju_dist3(d.site_xpos + 3 * a.foot_site, d.site_xpos + 3 * a.world_site);
    m.eq_data[mjNEQDATA * a.equality] = length - m.tendon_length0[a.tendon];
    m.eq_active[a.equality] = 1;
  }
}

// The anchor's rows in the last step: the tendon's equality (firm) or its frictionloss row (a
// bounded anchor). Each pushes the tendon's length with efc_force; the tendon runs from the foot
// to a site kAnchorLever ahead, so its length falls as the foot moves forward (d length / dx =
// -1) and the force on the foot along x is -efc_force.
double MujocoBackend::DoAnchorForce(int body) const {
  const MujocoAnchor& a = layout_.anchors[static_cast<std::size_t>(body)];
  const mjData& d = *d_;
  double force = 0.0;
  for (int i = 0; i < d.nefc; ++i) {
    const bool firm = d.efc_type[i] == mjCNSTR_EQUALITY && d.efc_id[i] == a.equality;
    const bool bounded = d.efc_type[i] == mjCNSTR_FRICTION_TENDON && d.efc_id[i] == a.tendon;
    if (firm || bounded) force -= d.efc_force[i];
  }
  return force;
}

void MujocoBackend::DoRemoveAnchor(int body) {
  const MujocoAnchor& a = layout_.anchors[static_cast<std::size_t>(body)];
  m_->tendon_frictionloss[a.tendon] = 0.0;
  m_->eq_active[a.equality] = 0;
}

}  // namespace

std::unique_ptr<PhysicsBackend> make_mujoco_backend() {
  return std::make_unique<MujocoBackend>();
}

}  // namespace gaitlab
