// Artefact probes: what an engine does to a walker, measured from the State stream alone, so
// that every backend is measured by the same code. Feed every control step's State to
// observe(); read metrics() at the end. A metric that does not apply (no feet in a box scene,
// energy in a driven scene) is empty.
#pragma once

#include <optional>
#include <vector>

#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

struct ArtefactMetrics {
  // Foot metrics follow the foot's material point under its contacts (the centroid of its
  // contact points), not its centre of mass, so that a foot rolling or tipping over its toe
  // is not counted as sliding: between two control steps in which a foot stays loaded, the
  // point of the foot that was at the contact centroid moves by (dx, dy).
  std::optional<double> foot_bounce_mps;       // largest |dy| / dt of a loaded foot
  std::optional<double> contact_events_per_s;  // feet's contact make + break events per second
  std::optional<double> max_stance_gap_m;      // largest lift of a foot during a brief break
  std::optional<double> foot_slip_m;           // sum of |dx| of loaded feet, both feet
  double max_penetration_m = 0.0;              // deepest point of any body below the ground surface
  double out_of_plane_m = 0.0;                 // largest |z| of any body (3D engines)
  double out_of_plane_tilt = 0.0;              // largest tilt of any body, radians
  // Largest distance between a joint's two anchor copies (a prismatic joint's: across its axis).
  double joint_separation_m = 0.0;
  // Passive scenes only: (E_end - E_start) / (E_start - E_rest), the change of the mechanical
  // energy over the energy that can move (ProbeOptions::rest_energy): a pendulum that stops
  // has lost 100%, whatever height its pivot is at above the ground.
  std::optional<double> energy_drift;
};

struct ProbeOptions {
  // A passive scene (no actuation: its mechanical energy should be conserved) gives the least
  // energy it can have, in energy()'s terms: e.g. a pendulum hanging still. Empty: a driven
  // scene, no energy_drift.
  std::optional<double> rest_energy;
  // A foot is "loaded" when its normal force exceeds this fraction of the robot's weight.
  double load_fraction = 0.05;
  // A contact break shorter than this counts as a bounce within a stance.
  double stance_break_s = 0.1;
};

// The rule of foot_slip_m for one foot, on its own so that studies of the slide
// (benchmarks/slip_study) measure exactly what the probes do: each control step, whether the
// foot touches the ground and is loaded (its normal force above load_fraction of `weight`), and,
// when it was loaded at the step before too, how far the point of the foot that was then at its
// contact centroid has moved.
class LoadedFootPoint {
 public:
  struct Step {
    bool touching = false;
    bool loaded = false;
    double load = 0.0;          // normal force / weight
    std::optional<Vec2> moved;  // loaded at this step and the one before
  };
  LoadedFootPoint(int body, double weight, double load_fraction)
      : body_(body), weight_(weight), load_fraction_(load_fraction) {}
  int body() const { return body_; }
  Step observe(const State& state);

 private:
  int body_;
  double weight_;
  double load_fraction_;
  bool loaded_ = false;
  Vec2 point_local_;  // the material point under the contacts at the last loaded step
  Vec2 point_world_;
};

// The bodies of role left_foot and right_foot, in that order (those the robot has).
std::vector<int> foot_bodies(const RobotDescription& robot);

class ArtefactProbes {
 public:
  ArtefactProbes(const RobotDescription& robot, const WorldSettings& settings,
                 ProbeOptions options = {});
  void observe(const State& state);
  ArtefactMetrics metrics() const;

  // Mechanical energy (kinetic + potential relative to the ground height) of a State.
  double energy(const State& state) const;

 private:
  struct Foot {
    LoadedFootPoint point;
    bool in_contact = false;
    double last_contact_time = -1e9;
    int events = 0;
    double slip = 0.0;
    double max_speed = 0.0;
    double max_gap = 0.0;
  };
  void observe_foot(Foot& foot, const State& state);

  const RobotDescription& robot_;
  WorldSettings settings_;
  ProbeOptions options_;
  double weight_ = 0.0;
  std::vector<Foot> feet_;
  ArtefactMetrics m_;
  bool first_ = true;
  double start_time_ = 0.0;
  double last_time_ = 0.0;
  double start_energy_ = 0.0;
  double last_energy_ = 0.0;
};

}  // namespace gaitlab
