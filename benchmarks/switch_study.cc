// switch_study: one controller handed control at seeded random moments of another's episode,
// and handed back: the check of a jump that takes over from a walk "regardless of which state
// the robot is in" (the seed paper's goal), per engine. At each moment t (uniform in
// [--from, --to] s, drawn from --seed) the episode runs the walk until t, the jump from t to
// t + --jump-seconds, then the walk again for --after seconds (control/switching_policy.h; each
// controller's clock starts when it takes control). Counted per moment:
//   rise_m        the most the robot's lowest point rose above the ground during the jump
//                 (control/step_terms.h's clearance);
//   head_high     the head high (step_terms.h's rule) when the walk takes control back;
//   jumped        rise_m >= --rise and head_high;
//   changes_after the foot changes once the walk is back; walks_on: at least --changes.
// It measures, it does not check: the figures are for a controller's README and the notes.
// Usage: switch_study --robot FILE --walk FILE --jump FILE [--backend NAME|all] [--moments N]
//                     [--seed S] [--from T] [--to T] [--jump-seconds T] [--after T]
//                     [--rise M] [--changes N] [--anchoring on|off] [--json]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "control/controller_file.h"
#include "control/episode.h"
#include "control/switching_policy.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "util/random.h"

namespace gaitlab::bench {
namespace {

struct Options {
  std::string robot, walk, jump, backend = "all";
  int moments = 20;
  std::uint64_t seed = 1;
  double from = 2.0, to = 34.0, jump_seconds = 3.0, after = 10.0;
  double rise = 0.2;
  int changes = 5;
  bool anchoring = false;
  bool json = false;
};

struct Moment {
  double time = 0.0;
  double rise_m = 0.0;
  bool head_high = false;
  int changes_after = 0;
  bool failed = false;
};

// The jump's rise, the head when the walk is back, the foot changes after.
class SwitchRecorder final : public EpisodeObserver {
 public:
  SwitchRecorder(int jump_step, int back_step, Moment& m)
      : jump_(jump_step), back_(back_step), m_(m) {}
  void begin(const State&, const StepTerms&) override {}
  bool observe(const EpisodeStep& step) override {
    const int k = step.index;  // the step's policy acted on the State of step k - 1
    if (k >= jump_ && k < back_) m_.rise_m = std::max(m_.rise_m, step.terms.clearance);
    if (k == back_ - 1) m_.head_high = !step.terms.head_low;
    if (k >= back_ && step.terms.foot_changed) ++m_.changes_after;
    return true;
  }

 private:
  int jump_, back_;
  Moment& m_;
};

std::vector<double> moment_times(const Options& o) {
  std::mt19937_64 rng(o.seed);
  std::vector<double> t(static_cast<std::size_t>(o.moments));
  for (double& x : t) x = o.from + (o.to - o.from) * uniform01(rng);
  return t;
}

Moment run_moment(const Options& o, const RobotDescription& robot, const std::string& backend,
                  const WorldSettings& world, SwitchingPolicy& policy, double t) {
  const int jump_step = static_cast<int>(std::lround(t / world.control_dt));
  const int back_step =
      jump_step + static_cast<int>(std::lround(o.jump_seconds / world.control_dt));
  policy.set_schedule({{jump_step, 1}, {back_step, 0}});
  StepTermsConfig terms;
  terms.clearance = true;
  Episode episode(robot, make_backend(backend), terms);
  EpisodeSettings length;
  length.seconds = t + o.jump_seconds + o.after;
  Moment m;
  m.time = t;
  SwitchRecorder recorder(jump_step, back_step, m);
  m.failed = episode.run(&policy, world, length, 0, {&recorder}).failed;
  return m;
}

void run(const Options& o) {
  const RobotDescription robot = load_robot(o.robot);
  WorldSettings world = world_for(robot);
  world.anchoring.enabled = o.anchoring;
  const std::vector<std::string> backends =
      o.backend == "all" ? backend_names() : std::vector<std::string>{o.backend};
  const std::vector<double> times = moment_times(o);
  std::vector<NamedPolicy> p;
  p.push_back({"walk", make_policy(load_controller(o.walk, robot), robot)});
  p.push_back({"jump", make_policy(load_controller(o.jump, robot), robot)});
  SwitchingPolicy policy(std::move(p));  // each episode's set_ground starts it afresh
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  if (!o.json) {
    std::printf(
        "| engine | jumped (rise >= %.2f m, head high %.1f s later) | walks on (>= %d "
        "foot changes in %.0f s) | mean rise |\n|---|---|---|---|\n",
        o.rise, o.jump_seconds, o.changes, o.after);
  }
  for (const std::string& backend : backends) {
    int jumped = 0, walks_on = 0;
    double rise = 0.0;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const double t : times) {
      const Moment m = run_moment(o, robot, backend, world, policy, t);
      const bool j = m.rise_m >= o.rise && m.head_high && !m.failed;
      const bool w = m.changes_after >= o.changes && !m.failed;
      jumped += j;
      walks_on += w;
      rise += m.rise_m / static_cast<double>(times.size());
      rows.push_back({{"time", m.time},
                      {"rise_m", m.rise_m},
                      {"head_high", m.head_high},
                      {"jumped", j},
                      {"changes_after", m.changes_after},
                      {"walks_on", w},
                      {"failed", m.failed}});
    }
    if (o.json) {
      out.push_back({{"backend", backend},
                     {"moments", o.moments},
                     {"jumped", jumped},
                     {"walks_on", walks_on},
                     {"mean_rise_m", rise},
                     {"moments_detail", rows}});
    } else {
      std::printf("| %s | %d of %d | %d of %d | %.3f m |\n", backend.c_str(), jumped, o.moments,
                  walks_on, o.moments, rise);
      std::fflush(stdout);
    }
  }
  if (o.json) std::cout << out.dump(2) << "\n";
}

}  // namespace
}  // namespace gaitlab::bench

int main(int argc, char** argv) {
  using namespace gaitlab;
  bench::Options o;
  CLI::App app{
      "A controller switched in at seeded random moments of another's episode and "
      "switched back: how often it jumps, and how often the walk walks on.",
      "switch_study"};
  app.add_option("--robot", o.robot, "Robot file")->required()->check(CLI::ExistingFile);
  app.add_option("--walk", o.walk, "The controller in control before and after")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--jump", o.jump, "The controller switched in")
      ->required()
      ->check(CLI::ExistingFile);
  add_backend_option(app, o.backend, true);
  app.add_option("--moments", o.moments, "Moments to switch at")->check(CLI::Range(1, 10000));
  app.add_option("--seed", o.seed, "Seed of the moments");
  app.add_option("--from", o.from, "Earliest moment, s")->check(number_in(0.0, 1e5));
  app.add_option("--to", o.to, "Latest moment, s")->check(number_in(0.0, 1e5));
  app.add_option("--jump-seconds", o.jump_seconds, "How long the jump has control, s")
      ->check(number_in(0.0, 1e3));
  app.add_option("--after", o.after, "How long the walk goes on after, s")
      ->check(number_in(0.0, 1e4));
  app.add_option("--rise", o.rise, "A jump: the lowest point rises at least this much, m")
      ->check(number_in(0.0, 100.0));
  app.add_option("--changes", o.changes, "Walks on: at least this many foot changes")
      ->check(CLI::Range(0, 100000));
  add_anchoring_option(app, o.anchoring);
  app.add_flag("--json", o.json, "One JSON array, every moment listed");
  return run_program(app, argc, argv, [&] {
    if (o.to < o.from) throw CLI::ValidationError("--to", "must be at least --from");
    bench::run(o);
  });
}
