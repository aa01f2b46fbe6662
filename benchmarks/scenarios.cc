#include "benchmarks/scenarios.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "benchmarks/reference.h"
#include "control/controller.h"
#include "control/controller_file.h"
#include "physics/error.h"
#include "physics/geometry.h"
#include "physics/probes.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "robots/mass_properties.h"

namespace gaitlab::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Scenario constants (documented in scenarios.h).
constexpr double kDropHeight = 0.3;    // m
constexpr double kSettleSpeed = 0.05;  // m/s: "settled" once every body is slower
// push (scenarios.h explains the choice): a smooth push on the pelvis on slippery ground.
constexpr double kPushForce = 30.0;             // N, peak
constexpr double kPushStart = 1.0;              // s
constexpr double kPushLength = 3.0;             // s: force 30 sin^2(pi (t - 1) / 3)
constexpr double kPushSeconds = 7.0;            // s, the episode
constexpr double kPushGroundFriction = 0.0009;  // mix_friction(1, 0.0009) = 0.03 for the feet
// push-hard: docs/engines.md's bare-engine push, 150 N on the upper torso as a step of 1 s,
// ordinary ground.
constexpr double kPushHardForce = 150.0;       // N
constexpr double kUpright = 0.9;               // head above this share of its start: upright
constexpr double kFallen = 0.5;                // head below this share: fallen
constexpr double kFootOrderHysteresis = 0.05;  // m, as the walk fitness
constexpr double kSlideTiltDeg = 40.0;
constexpr double kSlideBoxFriction = 0.8;
constexpr double kSlideGroundFriction = 0.3125;  // mix_friction(0.8, 0.3125) = 0.5
// bounce: a ball dropped from rest, its lowest point kBounceHeight above the ground, once per
// restitution of kBounceRestitutions (the ground's is 0, so the contact's is the ball's).
constexpr double kBounceHeight = 1.0;   // m: lands at 4.4 m/s, well above the 1 m/s threshold
constexpr double kBounceSeconds = 1.5;  // s: the fall (0.45 s), a rebound of e = 1 and settling
constexpr double kBounceRestitutions[] = {0.0, 0.25, 0.5, 0.75, 1.0};
// stack: five 0.2 m boxes of 1 kg, one on another, and a pyramid of six (3, 2, 1, the base
// boxes 1 cm apart), each 10 s. A box "topples" when it turns more than kToppleAngle.
constexpr double kStackBox = 0.2;  // m
constexpr int kStackHeight = 5;
constexpr double kPyramidGap = 0.01;    // m between the base boxes
constexpr double kToppleAngle = 0.2;    // rad
constexpr double kStackSeconds = 10.0;  // s
// pendulum-large: the rod starts 80 degrees above horizontal, 10 degrees short of upright.
constexpr double kLargeSwingStart = 80.0 * std::numbers::pi / 180.0;
// double-pendulum: the reference's Runge-Kutta step (its convergence is tested), and how far the
// far end of the second rod may be from the reference's before the engine has left it.
constexpr double kReferenceDt = 1e-5;         // s
constexpr double kDivergenceDistance = 0.05;  // m

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

void put(RunResult& r, std::string key, Metric value) {
  for (auto& [k, v] : r.metrics) {
    if (k == key) {
      v = value;
      return;
    }
  }
  r.metrics.emplace_back(std::move(key), value);
}

void put_probes(RunResult& r, const ArtefactMetrics& m) {
  put(r, "foot_bounce_mps", m.foot_bounce_mps);
  put(r, "contact_events_per_s", m.contact_events_per_s);
  put(r, "foot_slip_m", m.foot_slip_m);
  put(r, "max_penetration_m", m.max_penetration_m);
  put(r, "out_of_plane_m", m.out_of_plane_m);
  put(r, "joint_separation_m", m.joint_separation_m);
  put(r, "energy_drift", m.energy_drift);
  put(r, "max_stance_gap_m", m.max_stance_gap_m);
  put(r, "out_of_plane_tilt_rad", m.out_of_plane_tilt);
}

// The potential energy, in ArtefactProbes::energy's terms, of a mass m whose centre hangs at
// `distance` straight below (along gravity) `pivot`: a pendulum at rest, the least energy it
// can have.
double hanging_energy(double m, Vec2 pivot, double distance, const WorldSettings& settings) {
  const Vec2 g = settings.gravity;
  const double norm = std::hypot(g.x, g.y);
  const Vec2 c = pivot + (distance / norm) * g;
  return -m * (g.x * c.x + g.y * (c.y - settings.ground_height));
}

int control_steps(double seconds, const WorldSettings& settings) {
  return std::max(1, static_cast<int>(std::lround(seconds / settings.control_dt)));
}

// What a humanoid episode did, beyond the probes: head, falls, distance, steps, settling.
class HumanoidWatch {
 public:
  HumanoidWatch(const RobotDescription& robot, const State& initial) : robot_(robot) {
    head_ = robot.body_with_role(BodyRole::kHead);
    left_ = robot.body_with_role(BodyRole::kLeftFoot);
    right_ = robot.body_with_role(BodyRole::kRightFoot);
    for (int f : {left_, right_}) {
      if (f < 0) continue;
      const BodyState& b = initial.bodies[f];
      Sole sole;
      sole.body = f;
      sole.x0 = center_of_mass(robot.bodies[f], b).x;
      soles_.push_back(sole);
    }
    head0_ = head_ >= 0 ? initial.bodies[head_].y : 1.0;
    com0_ = com(initial);
    foot0_ = left_ >= 0 ? center_of_mass(robot.bodies[left_], initial.bodies[left_]).x : 0.0;
    t0_ = last_t_ = initial.time;
  }

  void observe(const State& s) {
    const double dt = s.time - last_t_;
    last_t_ = s.time;
    if (head_ >= 0) {
      const double f = s.bodies[head_].y / head0_;
      lowest_head_ = std::min(lowest_head_, f);
      if (f >= kUpright) upright_s_ += dt;
      if (!down_ && f < kFallen) {
        down_ = true;
        ++falls_;
      } else if (down_ && f >= kUpright) {
        down_ = false;  // got up again: the next drop is another fall
      }
    }
    if (!s.anchors.empty()) anchored_s_ += dt;
    for (Sole& sole : soles_) {
      const BodyState& b = s.bodies[sole.body];
      sole.drift =
          std::max(sole.drift, std::abs(center_of_mass(robot_.bodies[sole.body], b).x - sole.x0));
    }
    const Vec2 c = com(s);
    max_dx_ = std::max(max_dx_, std::abs(c.x - com0_.x));
    com_end_ = c;
    if (!s.contacts.empty() && touchdown_ < 0.0) touchdown_ = s.time;
    if (touchdown_ >= 0.0) max_rebound_ = std::max(max_rebound_, com_velocity(s).y);
    for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
      const Vec2 v = center_of_mass_velocity(robot_.bodies[i], s.bodies[i]);
      if (std::hypot(v.x, v.y) > kSettleSpeed) {
        last_moving_ = s.time;
        break;
      }
    }
    if (left_ >= 0 && right_ >= 0) {
      const double d = s.bodies[left_].x - s.bodies[right_].x;
      const int order = d > kFootOrderHysteresis ? 1 : d < -kFootOrderHysteresis ? -1 : order_;
      if (order_ != 0 && order != order_) ++switches_;
      order_ = order;
    }
  }

  TracePoint trace(const State& s) const {
    TracePoint p;
    p.t = s.time;
    if (left_ >= 0) {
      const BodyDesc& foot = robot_.bodies[left_];
      p.foot_x = center_of_mass(foot, s.bodies[left_]).x - foot0_;
      p.foot_y = lowest_point(foot, s.bodies[left_]).y;
    }
    if (head_ >= 0) p.head_y = s.bodies[head_].y;
    if (!s.joints.empty()) p.angle = s.joints[0].angle;
    return p;
  }

  double lowest_head_fraction() const { return lowest_head_; }
  double upright_s() const { return upright_s_; }
  int falls() const { return falls_; }
  double distance() const { return com_end_.x - com0_.x; }
  double max_dx() const { return max_dx_; }
  int foot_switches() const { return switches_; }
  double max_rebound() const { return max_rebound_; }
  double anchored_s() const { return anchored_s_; }
  // The largest net horizontal displacement of a foot's centre of mass from its start (not
  // slip: a foot that steps or is carried by a falling body drifts too; slip is the probes'
  // foot_slip_m, physics/probes.h).
  double foot_drift() const {
    double d = 0.0;
    for (const Sole& sole : soles_) d = std::max(d, sole.drift);
    return d;
  }
  // The time from the start after which no body moved faster than kSettleSpeed, or nothing if
  // something still did at the end.
  std::optional<double> settling_time() const {
    if (last_moving_ >= last_t_) return std::nullopt;
    return std::max(0.0, last_moving_ - t0_);
  }

 private:
  Vec2 com(const State& s) const {
    Vec2 sum;
    double m = 0.0;
    for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
      const double mi = robot_.bodies[i].mass.mass;
      sum = sum + mi * center_of_mass(robot_.bodies[i], s.bodies[i]);
      m += mi;
    }
    return m > 0.0 ? (1.0 / m) * sum : sum;
  }
  Vec2 com_velocity(const State& s) const {
    Vec2 sum;
    double m = 0.0;
    for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
      const double mi = robot_.bodies[i].mass.mass;
      sum = sum + mi * center_of_mass_velocity(robot_.bodies[i], s.bodies[i]);
      m += mi;
    }
    return m > 0.0 ? (1.0 / m) * sum : sum;
  }

  struct Sole {
    int body = -1;
    double x0 = 0.0;
    double drift = 0.0;
  };

  const RobotDescription& robot_;
  int head_ = -1, left_ = -1, right_ = -1;
  std::vector<Sole> soles_;
  double anchored_s_ = 0.0;
  double head0_ = 1.0;
  Vec2 com0_, com_end_;
  double foot0_ = 0.0;
  double t0_ = 0.0, last_t_ = 0.0;
  double lowest_head_ = 1.0;
  double upright_s_ = 0.0;
  int falls_ = 0;
  bool down_ = false;
  double max_dx_ = 0.0;
  double touchdown_ = -1.0;
  double max_rebound_ = 0.0;
  double last_moving_ = 0.0;
  int order_ = 0;
  int switches_ = 0;
};

// One episode of any scene: a fresh world, `drive` before every control step, the probes and
// the watch after it. A SimulationError (the physics blew up) ends it early and is reported.
struct Episode {
  ArtefactMetrics probes;
  std::optional<HumanoidWatch> watch;
  std::vector<TracePoint> trace;
  long steps = 0;
  double seconds = 0.0;
  double wall_s = 0.0;
  std::string error;        // the SimulationError's message, if the physics blew up
  int engine_messages = 0;  // what the engine said about itself (physics/engine_messages.h)
};

template <class Drive, class Observe>
Episode run_episode(std::string_view backend, const RobotDescription& robot,
                    const WorldSettings& settings, std::span<const BodyState> initial,
                    double seconds, ProbeOptions probe_options, Drive drive, Observe observe) {
  Simulation sim(make_backend(backend));
  sim.reset(robot, settings, initial);
  ArtefactProbes probes(robot, settings, probe_options);
  Episode e;
  e.watch.emplace(robot, sim.state());
  probes.observe(sim.state());
  e.trace.push_back(e.watch->trace(sim.state()));
  const int n = control_steps(seconds, settings);
  const auto start = Clock::now();
  try {
    for (int i = 0; i < n; ++i) {
      drive(sim, i);
      sim.step();
      ++e.steps;
      probes.observe(sim.state());
      e.watch->observe(sim.state());
      observe(sim.state());
      e.trace.push_back(e.watch->trace(sim.state()));
    }
  } catch (const SimulationError& err) {
    e.error = err.what();
  }
  e.wall_s = seconds_since(start);
  e.engine_messages = sim.backend().engine_messages().count;
  e.seconds = sim.state().time;
  e.steps *= settings.substeps;
  e.probes = probes.metrics();
  return e;
}

void fill_common(RunResult& r, const Episode& e) {
  r.seconds = e.seconds;
  r.steps = e.steps;
  r.wall_s = e.wall_s;
  r.steps_per_s = e.wall_s > 0.0 ? static_cast<double>(e.steps) / e.wall_s : 0.0;
  put_probes(r, e.probes);
  put(r, "engine_messages", e.engine_messages);
  r.trace = e.trace;
}

void fill_humanoid(RunResult& r, const Episode& e) {
  fill_common(r, e);
  put(r, "blew_up", e.error.empty() ? 0.0 : 1.0);
  put(r, "lowest_head_fraction", e.watch->lowest_head_fraction());
  put(r, "time_upright_s", e.watch->upright_s());
  put(r, "falls", e.watch->falls());
  put(r, "foot_drift_m", e.watch->foot_drift());
  put(r, "anchored_s", e.watch->anchored_s());
}

std::string slip_words(const RunResult& r) {
  const Metric slip = r.metric("foot_slip_m");
  const Metric drift = r.metric("foot_drift_m");
  return slip && drift ? "slip " + fmt(*slip * 1000.0, 2) + " mm, foot drift " +
                             fmt(*drift * 1000.0, 2) + " mm"
                       : "";
}

std::string blown(const Episode& e) {
  return e.error.empty() ? "" : "; BLEW UP at " + fmt(e.seconds, 2) + " s";
}

double duration(const ScenarioOptions& o, double own) {
  return o.seconds > 0.0 ? o.seconds : own;
}

void hold_pose(const RobotDescription& robot, std::span<SpringCommand> springs) {
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    springs[j] = {robot.joints[j].max_stiffness, 0.0};
  }
}

// ------------------------------------------------------------------------------- scenarios

void drop(RunResult& r, const RobotDescription& robot, const WorldSettings& settings,
          const ScenarioOptions& o) {
  std::vector<BodyState> initial(robot.bodies.size());
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    initial[i].x = robot.bodies[i].position.x;
    initial[i].y = robot.bodies[i].position.y + kDropHeight;
    initial[i].angle = robot.bodies[i].angle;
  }
  const Episode e = run_episode(
      r.backend, robot, settings, initial, duration(o, 4.0), {}, [](Simulation&, int) {},
      [](const State&) {});
  fill_humanoid(r, e);
  put(r, "drop_height_m", kDropHeight);
  const std::optional<double> settle = e.watch->settling_time();
  put(r, "settling_time_s", settle);
  put(r, "max_rebound_mps", e.watch->max_rebound());
  r.summary = (settle ? "settled " + fmt(*settle, 2) + " s" : std::string("not settled")) +
              ", rebound " + fmt(e.watch->max_rebound(), 3) + " m/s" + blown(e);
}

void stand(RunResult& r, const RobotDescription& robot, const WorldSettings& settings,
           const ScenarioOptions& o) {
  const Episode e = run_episode(
      r.backend, robot, settings, {}, duration(o, 10.0), {},
      [&](Simulation& sim, int i) {
        if (i == 0) hold_pose(robot, sim.springs());
      },
      [](const State&) {});
  fill_humanoid(r, e);
  const bool stood = e.error.empty() && e.watch->lowest_head_fraction() >= kUpright;
  put(r, "stood", stood ? 1.0 : 0.0);
  r.summary = std::string(stood ? "stands" : "FALLS") + ", " + slip_words(r) + blown(e);
}

// push and push-hard: the humanoid held by its springs, a horizontal force on one body.
struct PushSpec {
  const char* body;
  double force;            // N, peak
  double start, length;    // s
  bool smooth;             // force sin^2 over the length, else a step
  double seconds;          // the episode
  double ground_friction;  // replaces the world's
};

void push(RunResult& r, const RobotDescription& robot, const WorldSettings& base,
          const ScenarioOptions& o, const PushSpec& p) {
  WorldSettings settings = base;
  settings.ground_friction = p.ground_friction;
  const double seconds = duration(o, p.seconds);
  const double scale = std::min(1.0, seconds / p.seconds);  // a shorter run: a shorter push
  const double start = scale * p.start, length = scale * p.length;
  int torso = robot.find_body(p.body);
  if (torso < 0) torso = robot.body_with_role(BodyRole::kHead);
  if (torso < 0) {
    throw std::invalid_argument(std::string("push: robot has no ") + p.body + " and no head");
  }
  const int on = static_cast<int>(std::lround(start / settings.control_dt));
  const int off =
      std::max(on + 1, static_cast<int>(std::lround((start + length) / settings.control_dt)));
  const Episode e = run_episode(
      r.backend, robot, settings, {}, seconds, {},
      [&](Simulation& sim, int i) {
        if (i == 0) hold_pose(robot, sim.springs());
        if (i < on || i > off) return;
        double f = i == off ? 0.0 : p.force;
        if (p.smooth) {
          // The profile at the middle of this control step.
          const double u = std::sin(std::numbers::pi * (i - on + 0.5) / (off - on));
          f *= u * u;
        }
        sim.backend().set_external_force(torso, {f, 0.0});
      },
      [](const State&) {});
  fill_humanoid(r, e);
  const bool fell = !e.error.empty() || e.watch->falls() > 0;
  const int foot = robot.body_with_role(BodyRole::kLeftFoot);
  put(r, "push_force_n", p.force);
  put(r, "push_s", (off - on) * settings.control_dt);
  put(r, "foot_mu",
      foot >= 0 ? Metric(mix_friction(robot.bodies[foot].friction, settings.ground_friction))
                : std::nullopt);
  put(r, "fell", fell ? 1.0 : 0.0);
  put(r, "com_dx_m", e.watch->distance());
  r.summary = std::string(fell ? "FALLS" : "stays up") + ", " + slip_words(r) + ", moved " +
              fmt(e.watch->distance(), 3) + " m" + blown(e);
}

void slide(RunResult& r, const WorldSettings& base, const ScenarioOptions& o) {
  const RobotDescription box = slide_box();
  WorldSettings settings = base;
  const double a = kSlideTiltDeg * std::numbers::pi / 180.0;
  const double g = std::hypot(base.gravity.x, base.gravity.y);
  settings.gravity = {g * std::sin(a), -g * std::cos(a)};
  settings.ground_friction = kSlideGroundFriction;
  const double mu = mix_friction(kSlideBoxFriction, kSlideGroundFriction);
  double x0 = 0.0, x1 = 0.0;
  bool first = true;
  const Episode e = run_episode(
      r.backend, box, settings, {}, duration(o, 2.0), {}, [](Simulation&, int) {},
      [&](const State& s) {
        if (first) first = false;
        x1 = s.bodies[0].x;
      });
  x0 = box.bodies[0].position.x;
  fill_common(r, e);
  const double analytic = 0.5 * g * (std::sin(a) - mu * std::cos(a)) * e.seconds * e.seconds;
  const double distance = x1 - x0;
  const double err = analytic != 0.0 ? (distance - analytic) / analytic : 0.0;
  put(r, "tilt_deg", kSlideTiltDeg);
  put(r, "mu", mu);
  put(r, "distance_m", distance);
  put(r, "analytic_m", analytic);
  put(r, "relative_error", err);
  r.summary = fmt(distance, 4) + " m vs analytic " + fmt(analytic, 4) + " m (" +
              fmt(100.0 * err, 2) + "%)" + blown(e);
}

// One drop of the bounce ball with restitution e: the apex of the first rebound above the
// ground (of the ball's lowest point), and how deep the ball's lowest point is below the ground
// at the end. An impact lasts less than a control step, so State's contacts, sampled once per
// control step, may never show it; a contact shows instead as a control step in which the
// ball's vertical velocity did not fall as in free fall (by g dt, half of that is the
// threshold). The rebound runs from the first such step until the next one after the ball has
// flown; the apex is taken from each of its samples as y + vy^2 / 2g (exact for a ballistic
// flight, so the sampling adds nothing), the largest.
struct Drop {
  double rebound_m = 0.0;
  double rest_depth_m = 0.0;
  Episode episode;
};

Drop drop_ball(std::string_view backend, const WorldSettings& settings, double e,
               const ScenarioOptions& o) {
  const RobotDescription ball = bounce_ball(e);
  const double radius = ball.bodies[0].shape.radius;
  const double g = std::hypot(settings.gravity.x, settings.gravity.y);
  enum class Phase { kFalling, kRebound, kDone } phase = Phase::kFalling;
  double rebound = 0.0, bottom = 0.0, last_vy = 0.0, last_t = 0.0;
  bool flown = false;
  Episode episode = run_episode(
      backend, ball, settings, {}, duration(o, kBounceSeconds), {}, [](Simulation&, int) {},
      [&](const State& s) {
        const BodyState& b = s.bodies[0];
        bottom = b.y - radius - settings.ground_at(b.x);
        const bool contact = b.vy > last_vy - 0.5 * g * (s.time - last_t);
        last_vy = b.vy;
        last_t = s.time;
        if (phase == Phase::kFalling && contact) phase = Phase::kRebound;
        if (phase != Phase::kRebound) return;
        if (contact && flown) {
          phase = Phase::kDone;
          return;
        }
        flown = flown || !contact;
        if (b.vy > 0.0) rebound = std::max(rebound, bottom + b.vy * b.vy / (2.0 * g));
      });
  episode.watch.reset();  // it refers to the ball, which ends here
  return Drop{rebound, -bottom, std::move(episode)};
}

// Ten thousandths of e, for the metric names: 0.25 -> "2500".
std::string restitution_tag(double e) {
  return std::to_string(static_cast<int>(std::lround(e * 10000.0)));
}

// A row of several episodes (bounce, stack): its timing is theirs together; its probes and
// trace are those of the first, which fill_common put in.
void add_timing(RunResult& r, const Episode& e) {
  r.steps += e.steps;
  r.wall_s += e.wall_s;
  r.steps_per_s = r.wall_s > 0.0 ? static_cast<double>(r.steps) / r.wall_s : 0.0;
}

void bounce(RunResult& r, const WorldSettings& settings, const ScenarioOptions& o) {
  std::string words;
  for (double e : kBounceRestitutions) {  // e = 0 first: the row's probes are its drop's
    const Drop d = drop_ball(r.backend, settings, e, o);
    const std::string tag = restitution_tag(e);
    const double expected = e * e * kBounceHeight;
    put(r, "rebound_m_e" + tag, d.rebound_m);
    if (e > 0.0) {
      add_timing(r, d.episode);
      put(r, "rebound_error_e" + tag, (d.rebound_m - expected) / expected);
    } else {
      fill_common(r, d.episode);  // the probes of the e = 0 drop: its penetration
      put(r, "rest_depth_m", d.rest_depth_m);
    }
    words += (words.empty() ? "" : ", ") + fmt(e, 2) + ": " + fmt(1000.0 * d.rebound_m, 1) +
             (e > 0.0 ? " mm (e^2 h " + fmt(1000.0 * expected, 1) + ")" : " mm");
  }
  r.summary =
      "rebounds " + words + "; rests " + fmt(1000.0 * *r.metric("rest_depth_m"), 2) + " mm deep";
}

// One stack scene at rest: how far its top box sank and drifted, whether a box toppled, and
// the ground's push on the bottom row against the stack's weight (the analytic rest: every box
// where it was put, the ground carrying the whole weight).
struct StackRun {
  double top_sink_m = 0.0;
  double top_drift_m = 0.0;
  bool toppled = false;
  double ground_load_error = 0.0;  // (ground's push - total weight) / total weight, at the end
  Episode episode;
};

StackRun run_stack(std::string_view backend, const RobotDescription& scene,
                   const WorldSettings& settings, const ScenarioOptions& o) {
  const std::size_t top = scene.bodies.size() - 1;
  const Vec2 start = scene.bodies[top].position;
  const double g = std::hypot(settings.gravity.x, settings.gravity.y);
  double weight = 0.0;
  for (const BodyDesc& b : scene.bodies) weight += b.mass.mass * g;
  double sink = 0.0, drift = 0.0, ground = 0.0;
  bool toppled = false;
  Episode episode = run_episode(
      backend, scene, settings, {}, duration(o, kStackSeconds), {}, [](Simulation&, int) {},
      [&](const State& s) {
        sink = std::max(sink, start.y - s.bodies[top].y);
        drift = std::max(drift, std::abs(s.bodies[top].x - start.x));
        for (const BodyState& b : s.bodies) toppled = toppled || std::abs(b.angle) > kToppleAngle;
        ground = 0.0;
        for (const ContactPoint& c : s.contacts) ground += c.normal_force;
      });
  episode.watch.reset();  // it refers to the scene, which the caller's temporary holds
  return StackRun{sink, drift, toppled, (ground - weight) / weight, std::move(episode)};
}

void stack(RunResult& r, const WorldSettings& settings, const ScenarioOptions& o) {
  std::string words;
  for (const bool pyramid : {false, true}) {
    const StackRun run = run_stack(r.backend, pyramid ? box_pyramid() : box_stack(), settings, o);
    if (pyramid) {
      add_timing(r, run.episode);
    } else {
      fill_common(r, run.episode);  // the row's probes: the stack's
    }
    const std::string prefix = pyramid ? "pyramid_" : "stack_";
    put(r, prefix + "top_sink_m", run.top_sink_m);
    put(r, prefix + "top_drift_m", run.top_drift_m);
    put(r, prefix + "toppled", run.toppled ? 1.0 : 0.0);
    put(r, prefix + "ground_load_error", run.ground_load_error);
    words += std::string(pyramid ? "; pyramid" : "stack") + (run.toppled ? " TOPPLES" : " stands") +
             ", top sinks " + fmt(1000.0 * run.top_sink_m, 2) + " mm, drifts " +
             fmt(1000.0 * run.top_drift_m, 2) + " mm";
  }
  r.summary = words;
}

// The reference of the double pendulum scene: the exact equations of its two rods.
DoublePendulum double_pendulum_reference(const RobotDescription& scene,
                                         const WorldSettings& settings) {
  const BodyDesc& a = scene.bodies[0];
  const BodyDesc& b = scene.bodies[1];
  DoublePendulum p;
  p.pivot = scene.joints[0].anchor;
  p.gravity = settings.gravity;
  p.m1 = a.mass.mass;
  p.i1 = a.mass.inertia;
  p.c1 = std::hypot(a.position.x - p.pivot.x, a.position.y - p.pivot.y);
  p.joint = std::hypot(scene.joints[1].anchor.x - p.pivot.x, scene.joints[1].anchor.y - p.pivot.y);
  p.m2 = b.mass.mass;
  p.i2 = b.mass.inertia;
  p.c2 =
      std::hypot(b.position.x - scene.joints[1].anchor.x, b.position.y - scene.joints[1].anchor.y);
  return p;
}

void double_pendulum(RunResult& r, const WorldSettings& settings, const ScenarioOptions& o) {
  const RobotDescription scene = double_pendulum_rods();
  const DoublePendulum p = double_pendulum_reference(scene, settings);
  const double length2 = 2.0 * p.c2;  // the rods are uniform: the far end is twice the centre
  const double seconds = duration(o, 10.0);
  const std::vector<DoublePendulumState> reference =
      integrate_double_pendulum(p, {}, seconds, settings.control_dt, kReferenceDt);
  const double g = std::hypot(settings.gravity.x, settings.gravity.y);
  // Both rods hanging still: the least energy the scene can have.
  ProbeOptions probe;
  probe.rest_energy = hanging_energy(p.m1, p.pivot, p.c1, settings) +
                      hanging_energy(p.m2, p.pivot, p.joint + p.c2, settings);
  std::optional<double> divergence;
  double largest_gap = 0.0;
  std::size_t k = 0;
  const Episode e = run_episode(
      r.backend, scene, settings, {}, seconds, probe, [](Simulation&, int) {},
      [&](const State& s) {
        if (++k >= reference.size()) return;
        const DoublePendulumState engine{s.bodies[0].angle, s.bodies[1].angle, s.bodies[0].omega,
                                         s.bodies[1].omega};
        const Vec2 d =
            double_pendulum_tip(p, engine, length2) - double_pendulum_tip(p, reference[k], length2);
        const double gap = std::hypot(d.x, d.y);
        largest_gap = std::max(largest_gap, gap);
        if (!divergence && gap > kDivergenceDistance) divergence = s.time;
      });
  fill_common(r, e);
  const double reference_drift =
      (double_pendulum_energy(p, reference.back()) - double_pendulum_energy(p, reference.front())) /
      (p.m1 * g * p.c1 + p.m2 * g * (p.joint + p.c2));
  put(r, "divergence_time_s", divergence);
  put(r, "largest_tip_gap_m", largest_gap);
  put(r, "reference_energy_drift", reference_drift);
  const Metric drift = r.metric("energy_drift");
  r.summary = (divergence ? "leaves the reference at " + fmt(*divergence, 2) + " s"
                          : "follows the reference the " + fmt(e.seconds, 1) + " s") +
              (drift ? ", energy drift " + fmt(100.0 * *drift, 3) + "%" : "") + blown(e);
}

void pendulum(RunResult& r, const WorldSettings& settings, const ScenarioOptions& o,
              double start_angle) {
  const RobotDescription rod = pendulum_rod(start_angle);
  // Crossings of the hanging angle, going down (angle decreasing), interpolated linearly.
  const JointDesc& joint = rod.joints[0];
  const BodyDesc& body = rod.bodies[0];
  const Vec2 arm = to_world(body.mass.center, body.position, body.angle) - joint.anchor;
  const double g = std::hypot(settings.gravity.x, settings.gravity.y);
  ProbeOptions probe;
  probe.rest_energy =
      hanging_energy(body.mass.mass, joint.anchor, std::hypot(arm.x, arm.y), settings);
  const double down = std::atan2(settings.gravity.y, settings.gravity.x);
  const double start = std::atan2(arm.y, arm.x);
  const double hanging = std::remainder(down - start, 2.0 * std::numbers::pi);  // joint angle
  const double amplitude = std::abs(hanging);
  std::vector<double> crossings;
  double last_a = 0.0, last_t = 0.0;
  const Episode e = run_episode(
      r.backend, rod, settings, {}, duration(o, 10.0), probe, [](Simulation&, int) {},
      [&](const State& s) {
        const double a = s.joints[0].angle - hanging;
        if (last_a > 0.0 && a <= 0.0 && hanging < 0.0) {
          crossings.push_back(last_t + (s.time - last_t) * last_a / (last_a - a));
        } else if (last_a < 0.0 && a >= 0.0 && hanging > 0.0) {
          crossings.push_back(last_t + (s.time - last_t) * last_a / (last_a - a));
        }
        last_a = a;
        last_t = s.time;
      });
  fill_common(r, e);
  const double d = std::hypot(arm.x, arm.y);
  const double inertia = body.mass.inertia + body.mass.mass * d * d;
  const double small = 2.0 * std::numbers::pi * std::sqrt(inertia / (body.mass.mass * g * d));
  const double analytic =
      small * 2.0 / std::numbers::pi * std::comp_ellint_1(std::sin(0.5 * amplitude));
  Metric period;
  if (crossings.size() >= 2) {
    period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  }
  put(r, "amplitude_rad", amplitude);
  put(r, "period_s", period);
  put(r, "analytic_period_s", analytic);
  put(r, "period_error", period ? Metric((*period - analytic) / analytic) : std::nullopt);
  const Metric drift = r.metric("energy_drift");
  r.summary = (period ? "T " + fmt(*period, 4) + " s vs " + fmt(analytic, 4) + " s"
                      : "T n/a (under 2 swings)") +
              (drift ? ", energy drift " + fmt(100.0 * *drift, 3) + "%" : "") + blown(e);
}

void gait(RunResult& r, const RobotDescription& robot, const WorldSettings& settings,
          const ScenarioOptions& o) {
  std::unique_ptr<Policy> controller;
  if (!o.controller.empty()) {
    controller = make_policy(load_controller(o.controller, robot), robot);
  } else {
    std::vector<SpringCommand> check(robot.joints.size());
    gait_pattern(robot, 0.0, check);  // a missing joint is an error before any world is made
  }
  const Episode e = run_episode(
      r.backend, robot, settings, {}, duration(o, 10.0), {},
      [&](Simulation& sim, int) {
        if (controller) {
          controller->set_ground(sim.settings());  // cheap: the terrain's heights are shared
          controller->act(sim.state(), sim.springs(), {});
        } else {
          gait_pattern(robot, sim.state().time, sim.springs());
        }
      },
      [](const State&) {});
  fill_humanoid(r, e);
  const int switches = e.watch->foot_switches();
  const Metric slip = r.metric("foot_slip_m");
  put(r, "distance_m", e.watch->distance());
  put(r, "foot_switches", switches);
  put(r, "slip_per_step_m", slip ? Metric(*slip / std::max(1, switches)) : std::nullopt);
  put(r, "controller", controller ? 1.0 : 0.0);
  r.summary = std::string(controller ? "controller" : "pattern") + ": " +
              fmt(e.watch->distance(), 2) + " m, upright " + fmt(e.watch->upright_s(), 1) + " s, " +
              std::to_string(e.watch->falls()) + " falls, " + std::to_string(switches) + " steps" +
              blown(e);
}

// Random springs for every control step: k uniform in [0, max_stiffness], rest uniform within
// the joint's limits (within +-0.5 rad when unlimited). std::mt19937_64's output is fixed by
// the standard and the uniform transform is spelled out, so the schedule is the same anywhere.
std::vector<SpringCommand> random_schedule(const RobotDescription& robot, int steps,
                                           std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<SpringCommand> out;
  out.reserve(static_cast<std::size_t>(steps) * robot.joints.size());
  for (int i = 0; i < steps; ++i) {
    for (const JointDesc& j : robot.joints) {
      const double k = uniform() * j.max_stiffness;
      const double lo = j.limited ? j.lower : -0.5, hi = j.limited ? j.upper : 0.5;
      out.push_back({k, lo + uniform() * (hi - lo)});
    }
  }
  return out;
}

void throughput(RunResult& r, const RobotDescription& robot, const WorldSettings& settings,
                const ScenarioOptions& o) {
  const int n = std::max(2, control_steps(duration(o, 40.0), settings));
  const std::size_t nj = robot.joints.size();
  const std::vector<SpringCommand> schedule = random_schedule(robot, n, o.seed);
  const auto apply = [&](Simulation& sim, int i) {
    std::copy_n(schedule.begin() + static_cast<std::ptrdiff_t>(i * nj), nj, sim.springs().begin());
  };

  // The warm-up run: probes and watch, not timed.
  const Episode e = run_episode(r.backend, robot, settings, {}, n * settings.control_dt, {}, apply,
                                [](const State&) {});
  fill_humanoid(r, e);
  r.trace.clear();
  if (!e.error.empty()) {
    r.summary = "BLEW UP at " + fmt(e.seconds, 2) + " s: " + e.error;
    put(r, "raw_steps_per_s", std::nullopt);
    put(r, "overhead", std::nullopt);
    return;
  }

  // Timed: world creation and the first control step are outside the timing.
  BareLoop raw = r.anchoring ? nullptr : bare_loop(r.backend);
  std::string raw_note;
  if (raw != nullptr) {
    try {
      check_bare_loop_supported(robot);
    } catch (const std::invalid_argument& err) {
      raw = nullptr;
      raw_note = err.what();
    }
  } else {
    raw_note = r.anchoring ? "the bare loops have no foot anchoring" : "no bare loop";
  }
  double best = std::numeric_limits<double>::infinity();
  double raw_best = std::numeric_limits<double>::infinity();
  double cpu_best = std::numeric_limits<double>::infinity();
  double raw_cpu_best = std::numeric_limits<double>::infinity();
  long timed = 0;
  std::vector<Vec2> gaitlab_com, raw_com;
  for (int rep = 0; rep < std::max(1, o.repeats); ++rep) {
    Simulation sim(make_backend(r.backend));
    sim.reset(robot, settings);
    apply(sim, 0);
    sim.step();
    const auto start = Clock::now();
    const double cpu0 = thread_cpu_seconds();
    for (int i = 1; i < n; ++i) {
      apply(sim, i);
      sim.step();
    }
    cpu_best = std::min(cpu_best, thread_cpu_seconds() - cpu0);
    best = std::min(best, seconds_since(start));
    timed = static_cast<long>(n - 1) * settings.substeps;
    gaitlab_com.clear();
    for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
      gaitlab_com.push_back(center_of_mass(robot.bodies[b], sim.state().bodies[b]));
    }
    if (raw != nullptr) {
      const BareLoopRun rr = raw(robot, settings, schedule, n);
      raw_best = std::min(raw_best, rr.wall_s);
      raw_cpu_best = std::min(raw_cpu_best, rr.cpu_s);
      raw_com = rr.com;
    }
  }
  r.steps = timed;
  r.wall_s = best;
  r.steps_per_s = static_cast<double>(timed) / best;
  put(r, "control_steps", n);
  put(r, "repeats", std::max(1, o.repeats));
  put(r, "cpu_steps_per_s", static_cast<double>(timed) / cpu_best);
  if (raw != nullptr) {
    const double raw_rate = static_cast<double>(timed) / raw_best;
    double diff = 0.0;
    for (std::size_t b = 0; b < raw_com.size(); ++b) {
      diff = std::max(diff,
                      std::hypot(raw_com[b].x - gaitlab_com[b].x, raw_com[b].y - gaitlab_com[b].y));
    }
    put(r, "raw_steps_per_s", raw_rate);
    put(r, "overhead", raw_rate / r.steps_per_s);
    put(r, "raw_final_com_diff_m", diff);
    put(r, "raw_cpu_steps_per_s", static_cast<double>(timed) / raw_cpu_best);
    put(r, "overhead_cpu", cpu_best / raw_cpu_best);
    r.summary = fmt(r.steps_per_s / 1000.0, 1) + "k/s vs raw " + fmt(raw_rate / 1000.0, 1) +
                "k/s, overhead " + fmt(raw_rate / r.steps_per_s, 3) + " (CPU time " +
                fmt(cpu_best / raw_cpu_best, 3) + ")";
  } else {
    put(r, "raw_steps_per_s", std::nullopt);
    put(r, "overhead", std::nullopt);
    put(r, "raw_final_com_diff_m", std::nullopt);
    put(r, "raw_cpu_steps_per_s", std::nullopt);
    put(r, "overhead_cpu", std::nullopt);
    r.summary = fmt(r.steps_per_s / 1000.0, 1) + "k/s; raw: " + raw_note;
  }
}

}  // namespace

std::filesystem::path ScenarioOptions::default_robot_path() {
  return std::filesystem::path(GAITLAB_SOURCE_DIR) / "robots/models/humanoid.toml";
}

const std::vector<std::string>& standard_metric_keys() {
  static const std::vector<std::string> keys = {
      "foot_bounce_mps", "contact_events_per_s", "foot_slip_m",  "max_penetration_m",
      "out_of_plane_m",  "joint_separation_m",   "energy_drift",
  };
  return keys;
}

Metric RunResult::metric(std::string_view key) const {
  for (const auto& [k, v] : metrics) {
    if (k == key) return v;
  }
  return std::nullopt;
}

const std::vector<ScenarioInfo>& scenarios() {
  static const std::vector<ScenarioInfo> all = {
      {"drop", "humanoid lifted 0.3 m falls passively"},
      {"stand", "humanoid held by its springs, 10 s"},
      {"push",
       "standing humanoid on slippery ground (foot mu 0.03) pushed at the pelvis, 30 N "
       "peak over 3 s, 7 s"},
      {"slide", "box under 40-degree tilted gravity, mu 0.5, 2 s"},
      {"pendulum", "rod released horizontal, 10 s"},
      {"pendulum-large", "rod released 10 degrees from upright (amplitude 170 degrees), 10 s"},
      {"double-pendulum",
       "two 1 m rods released horizontal, 10 s: energy drift, when the engine leaves the exact "
       "equations' trajectory"},
      {"stack",
       "five boxes one on another, and a pyramid of six, 10 s each: sink and drift of the top "
       "box, topples, the ground's load against the weight"},
      {"bounce",
       "ball dropped 1 m, restitution 0, 0.25, 0.5, 0.75 and 1: rebound against e^2 h, rest "
       "depth, 1.5 s each"},
      {"gait", "open-loop walking pattern (or --controller), 10 s"},
      {"throughput", "random springs, 40 s: gaitlab vs bare engine loop"},
  };
  return all;
}

const std::vector<ScenarioInfo>& variant_scenarios() {
  static const std::vector<ScenarioInfo> all = {
      {"push-hard",
       "the bare-engine push (docs/engines.md): 150 N on the upper torso for 1 s, ground mu 1, 6 s "
       "(topples the humanoid on every engine)"},
  };
  return all;
}

bool is_scenario(std::string_view name) {
  for (const auto* list : {&scenarios(), &variant_scenarios()}) {
    for (const ScenarioInfo& s : *list) {
      if (s.name == name) return true;
    }
  }
  return false;
}

RunResult run_scenario(std::string_view scenario, std::string_view backend, bool anchoring,
                       const ScenarioOptions& options) {
  if (!is_scenario(scenario)) {
    std::string known;
    for (const auto* list : {&scenarios(), &variant_scenarios()}) {
      for (const ScenarioInfo& s : *list) known += (known.empty() ? "" : ", ") + s.name;
    }
    throw std::invalid_argument("unknown scenario '" + std::string(scenario) +
                                "' (known: " + known + ")");
  }
  RunResult r;
  r.backend = std::string(backend);
  r.scenario = std::string(scenario);
  r.anchoring = anchoring;
  for (const std::string& k : standard_metric_keys()) r.metrics.emplace_back(k, std::nullopt);

  const bool humanoid = scenario != "slide" && scenario != "pendulum" &&
                        scenario != "pendulum-large" && scenario != "double-pendulum" &&
                        scenario != "bounce" && scenario != "stack";
  const RobotDescription robot = humanoid ? load_robot(options.robot) : RobotDescription{};
  WorldSettings settings = world_for(robot);
  if (options.substeps > 0) settings.substeps = options.substeps;
  apply_world_settings(settings, options.engine_options, "");
  settings.anchoring.enabled = anchoring;
  settings.terrain = generate_terrain(options.terrain);
  r.timestep = settings.physics_dt();
  r.substeps = settings.substeps;

  const Capabilities caps = make_backend(backend)->capabilities();  // throws if unknown
  if (anchoring && !caps.foot_anchoring) {
    r.skipped = "backend " + r.backend + " has no foot anchoring (capability not supported)";
    r.summary = "skipped: no foot anchoring";
    return r;
  }

  if (scenario == "drop") drop(r, robot, settings, options);
  if (scenario == "stand") stand(r, robot, settings, options);
  if (scenario == "push") {
    push(r, robot, settings, options,
         {"lower_torso", kPushForce, kPushStart, kPushLength, true, kPushSeconds,
          kPushGroundFriction});
  }
  if (scenario == "push-hard") {
    push(r, robot, settings, options,
         {"upper_torso", kPushHardForce, 1.0, 1.0, false, 6.0, settings.ground_friction});
  }
  if (scenario == "slide") slide(r, settings, options);
  if (scenario == "pendulum") pendulum(r, settings, options, 0.0);
  if (scenario == "pendulum-large") pendulum(r, settings, options, kLargeSwingStart);
  if (scenario == "double-pendulum") double_pendulum(r, settings, options);
  if (scenario == "bounce") bounce(r, settings, options);
  if (scenario == "stack") stack(r, settings, options);
  if (scenario == "gait") gait(r, robot, settings, options);
  if (scenario == "throughput") throughput(r, robot, settings, options);
  return r;
}

void gait_pattern(const RobotDescription& robot, double t, std::span<SpringCommand> springs,
                  const GaitPattern& g) {
  const auto joint = [&](const char* name) {
    const int j = robot.find_joint(name);
    if (j < 0) {
      throw std::invalid_argument("gait pattern: robot '" + robot.name + "' has no joint '" + name +
                                  "'");
    }
    return static_cast<std::size_t>(j);
  };
  hold_pose(robot, springs);
  const double ramp = g.ramp_s > 0.0 ? std::clamp(t / g.ramp_s, 0.0, 1.0) : 1.0;
  const double p = 2.0 * std::numbers::pi * g.frequency * t;
  const struct {
    const char* hip;
    const char* knee;
    const char* ankle;
    const char* shoulder;
    const char* elbow;
    double phase;
  } sides[] = {{"hip_l", "knee_l", "ankle_l", "shoulder_l", "elbow_l", 0.0},
               {"hip_r", "knee_r", "ankle_r", "shoulder_r", "elbow_r", std::numbers::pi}};
  for (const auto& side : sides) {
    const double s = std::sin(p + side.phase), c = std::cos(p + side.phase);
    springs[joint(side.hip)].rest = ramp * g.hip * s;
    springs[joint(side.knee)].rest = ramp * -g.knee * std::max(0.0, c);
    springs[joint(side.ankle)].rest =
        ramp * (g.ankle_lean + g.ankle_swing * std::max(0.0, c) - g.ankle_push * std::max(0.0, -c));
    springs[joint(side.shoulder)].rest = ramp * -g.shoulder * s;
    springs[joint(side.elbow)].rest = ramp * g.elbow;
  }
  springs[joint("waist")].rest = ramp * g.waist;
}

namespace {
Shape box_shape(double w, double h) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.half_extents = {0.5 * w, 0.5 * h};
  return s;
}
}  // namespace

RobotDescription slide_box() {
  RobotDescription r;
  r.name = "box";
  r.source = "bench::slide_box";
  BodyDesc b;
  b.name = "box";
  b.shape = box_shape(0.2, 0.2);
  b.mass = compute_mass_properties(b.shape, 1.0);
  b.position = {0.0, 0.1};
  b.friction = kSlideBoxFriction;
  r.bodies.push_back(b);
  return r;
}

RobotDescription bounce_ball(double restitution) {
  RobotDescription r;
  r.name = "ball";
  r.source = "bench::bounce_ball";
  BodyDesc b;
  b.name = "ball";
  b.shape.kind = ShapeKind::kCircle;
  b.shape.radius = 0.1;
  b.mass = compute_mass_properties(b.shape, 1.0 / (std::numbers::pi * 0.01));  // 1 kg
  b.position = {0.0, kBounceHeight + b.shape.radius};
  b.restitution = restitution;
  r.bodies.push_back(b);
  return r;
}

namespace {
void add_stack_box(RobotDescription& r, double x, double y) {
  BodyDesc b;
  b.name = "box" + std::to_string(r.bodies.size() + 1);
  b.shape = box_shape(kStackBox, kStackBox);
  b.mass = compute_mass_properties(b.shape, 1.0 / (kStackBox * kStackBox));  // 1 kg
  b.position = {x, y};
  r.bodies.push_back(b);
}
}  // namespace

RobotDescription box_stack() {
  RobotDescription r;
  r.name = "stack";
  r.source = "bench::box_stack";
  for (int i = 0; i < kStackHeight; ++i) add_stack_box(r, 0.0, kStackBox * (i + 0.5));
  return r;
}

RobotDescription box_pyramid() {
  RobotDescription r;
  r.name = "pyramid";
  r.source = "bench::box_pyramid";
  const double pitch = kStackBox + kPyramidGap;
  for (int row = 0; row < 3; ++row) {
    for (int k = 0; k < 3 - row; ++k) {
      add_stack_box(r, pitch * (k - 0.5 * (2 - row)), kStackBox * (row + 0.5));
    }
  }
  return r;
}

RobotDescription double_pendulum_rods() {
  RobotDescription r;
  r.name = "double-pendulum";
  r.source = "bench::double_pendulum_rods";
  for (int i = 0; i < 2; ++i) {
    BodyDesc b;
    b.name = i == 0 ? "rod1" : "rod2";
    b.shape = box_shape(1.0, 0.04);
    b.mass = compute_mass_properties(b.shape, 25.0);  // 1 kg
    b.position = {0.5 + i, 3.0};
    r.bodies.push_back(b);
    JointDesc j;
    j.name = i == 0 ? "pivot" : "elbow";
    j.parent = i == 0 ? kGround : 0;
    j.child = i;
    j.anchor = {static_cast<double>(i), 3.0};
    j.local_anchor_parent = i == 0 ? j.anchor : to_local(j.anchor, r.bodies[0].position, 0.0);
    j.local_anchor_child = to_local(j.anchor, b.position, b.angle);
    r.joints.push_back(j);
  }
  return r;
}

RobotDescription pendulum_rod(double start_angle) {
  RobotDescription r;
  r.name = "pendulum";
  r.source = "bench::pendulum_rod";
  BodyDesc b;
  b.name = "rod";
  b.shape = box_shape(1.0, 0.04);
  b.mass = compute_mass_properties(b.shape, 1.0);
  b.angle = start_angle;
  b.position = {0.5 * std::cos(start_angle), 2.0 + 0.5 * std::sin(start_angle)};
  r.bodies.push_back(b);
  JointDesc j;
  j.name = "pivot";
  j.parent = kGround;
  j.child = 0;
  j.anchor = {0.0, 2.0};
  j.local_anchor_parent = j.anchor;
  j.local_anchor_child = to_local(j.anchor, b.position, b.angle);
  r.joints.push_back(j);
  return r;
}

}  // namespace gaitlab::bench
