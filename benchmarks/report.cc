#include "benchmarks/report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "apps/report/gnuplot.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/format.h"

namespace gaitlab::bench {

namespace {

// A CSV number: the shortest round-trip decimal, empty where there is none.
std::string number(double v) {
  return std::isfinite(v) ? format_double(v) : "";
}

// A JSON number, or null for a metric that does not apply or is not finite.
nlohmann::ordered_json json_number(const Metric& m) {
  return m && std::isfinite(*m) ? nlohmann::ordered_json(*m) : nlohmann::ordered_json(nullptr);
}

std::string cell(const Metric& m, double scale, int precision) {
  if (!m) return "-";
  std::ostringstream s;
  const double v = *m * scale;
  if (v != 0.0 && (std::abs(v) < std::pow(10.0, -precision) || std::abs(v) >= 1e6)) {
    s << std::scientific << std::setprecision(1) << v;
  } else {
    s << std::fixed << std::setprecision(precision) << v;
  }
  return s.str();
}

std::string anchoring_word(bool on) {
  return on ? "on" : "off";
}

}  // namespace

void print_table(std::ostream& out, const std::vector<RunResult>& rows) {
  out << std::left << std::setw(7) << "backend"
      << "  " << std::setw(15) << "scenario"
      << " " << std::setw(4) << "anch" << std::right << std::setw(4) << "sub" << std::setw(10)
      << "steps/s" << std::setw(10) << "slip mm" << std::setw(10) << "bounce" << std::setw(9)
      << "events/s" << std::setw(9) << "pen mm" << std::setw(9) << "plane mm" << std::setw(9)
      << "sep mm"
      << "  "
      << "result\n";
  for (const RunResult& r : rows) {
    out << std::left << std::setw(7) << r.backend << "  " << std::setw(15) << r.scenario << " "
        << std::setw(4) << anchoring_word(r.anchoring) << std::right << std::setw(4) << r.substeps;
    if (!r.skipped.empty()) {
      out << std::setw(10) << "-" << std::setw(10) << "-" << std::setw(10) << "-" << std::setw(9)
          << "-" << std::setw(9) << "-" << std::setw(9) << "-" << std::setw(9) << "-"
          << "  skipped: " << r.skipped << "\n";
      continue;
    }
    out << std::setw(10) << cell(r.steps_per_s, 1.0, 0) << std::setw(10)
        << cell(r.metric("foot_slip_m"), 1000.0, 2) << std::setw(10)
        << cell(r.metric("foot_bounce_mps"), 1.0, 3) << std::setw(9)
        << cell(r.metric("contact_events_per_s"), 1.0, 2) << std::setw(9)
        << cell(r.metric("max_penetration_m"), 1000.0, 2) << std::setw(9)
        << cell(r.metric("out_of_plane_m"), 1000.0, 3) << std::setw(9)
        << cell(r.metric("joint_separation_m"), 1000.0, 3) << "  " << r.summary << "\n";
  }
  out << "(slip, penetration, plane and separation in mm; bounce in m/s; steps are physics "
         "steps; wall time of throughput is the fastest of its repeats)\n";
}

void print_transfer_table(std::ostream& out, const std::vector<RunResult>& rows,
                          const std::string& controller) {
  out << "\nTransfer: " << controller << " replayed on every backend (scenario gait)\n";
  out << std::left << std::setw(8) << "backend" << std::setw(6) << "anch" << std::right
      << std::setw(12) << "distance m" << std::setw(12) << "upright s" << std::setw(7) << "falls"
      << std::setw(7) << "steps" << std::setw(15) << "slip/step mm" << std::setw(9) << "blew up"
      << "\n";
  for (const RunResult& r : rows) {
    if (r.scenario != "gait") continue;
    out << std::left << std::setw(8) << r.backend << std::setw(6) << anchoring_word(r.anchoring)
        << std::right;
    if (!r.skipped.empty()) {
      out << "  skipped: " << r.skipped << "\n";
      continue;
    }
    out << std::setw(12) << cell(r.metric("distance_m"), 1.0, 3) << std::setw(12)
        << cell(r.metric("time_upright_s"), 1.0, 2) << std::setw(7)
        << cell(r.metric("falls"), 1.0, 0) << std::setw(7)
        << cell(r.metric("foot_switches"), 1.0, 0) << std::setw(15)
        << cell(r.metric("slip_per_step_m"), 1000.0, 2) << std::setw(9)
        << (r.metric("blew_up").value_or(0.0) > 0.0 ? "yes" : "no") << "\n";
  }
}

std::string to_json(const std::vector<RunResult>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const RunResult& r : rows) {
    const bool run = r.skipped.empty();
    const auto if_run = [run](double v) { return json_number(run ? Metric(v) : std::nullopt); };
    nlohmann::ordered_json row{
        {"backend", r.backend},
        {"scenario", r.scenario},
        {"anchoring", r.anchoring},
        {"skipped", run ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.skipped)},
        {"timestep", json_number(r.timestep)},
        {"substeps", r.substeps},
        {"seconds", json_number(r.seconds)},
        {"steps", r.steps},
        {"wall_s", if_run(r.wall_s)},
        {"steps_per_s", if_run(r.steps_per_s)}};
    if (r.scenario == "throughput") {
      row["raw_steps_per_s"] = json_number(r.metric("raw_steps_per_s"));
      row["overhead"] = json_number(r.metric("overhead"));
    }
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    for (const auto& [key, value] : r.metrics) metrics[key] = json_number(value);
    row["metrics"] = metrics;
    out.push_back(row);
  }
  return out.dump(2) + "\n";
}

std::string to_csv(const std::vector<RunResult>& rows) {
  std::vector<std::string> keys;
  for (const RunResult& r : rows) {
    for (const auto& [k, v] : r.metrics) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  }
  const auto csv_text = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  };
  std::ostringstream o;
  o << "backend,scenario,anchoring,skipped,timestep,substeps,seconds,steps,wall_s,steps_per_s";
  for (const std::string& k : keys) o << ',' << k;
  o << '\n';
  for (const RunResult& r : rows) {
    const bool run = r.skipped.empty();
    o << r.backend << ',' << r.scenario << ',' << anchoring_word(r.anchoring) << ','
      << csv_text(r.skipped) << ',' << number(r.timestep) << ',' << r.substeps << ','
      << number(r.seconds) << ',' << r.steps << ',' << (run ? number(r.wall_s) : "") << ','
      << (run ? number(r.steps_per_s) : "");
    for (const std::string& k : keys) {
      const Metric m = r.metric(k);
      o << ',' << (m ? number(*m) : "");
    }
    o << '\n';
  }
  return o.str();
}

namespace {

// gnuplot's own strings: single-quoted, with ' doubled.
std::string gp(const std::string& text) {
  return report::gnuplot_string(text);
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

}  // namespace

void require_gnuplot() {
  if (!report::find_on_path("gnuplot")) {
    throw Error(
        "--plots needs gnuplot on PATH (Debian package gnuplot-nox; scripts/setup installs it)");
  }
}

std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const std::vector<RunResult>& rows) {
  require_gnuplot();
  std::filesystem::create_directories(dir / "data");
  const std::filesystem::path abs = std::filesystem::absolute(dir);

  // One data file per run with a trace: t, foot_x mm, foot_y mm, head_y m, angle rad.
  std::map<std::string, std::vector<const RunResult*>> by_scenario;
  std::vector<std::string> backends;
  for (const RunResult& r : rows) {
    if (!r.skipped.empty() || r.trace.empty()) continue;
    if (std::find(backends.begin(), backends.end(), r.backend) == backends.end()) {
      backends.push_back(r.backend);
    }
    by_scenario[r.scenario].push_back(&r);
    std::ostringstream d;
    d << "# " << r.scenario << " on " << r.backend << ", anchoring " << anchoring_word(r.anchoring)
      << "\n# t_s foot_x_mm foot_y_mm head_y_m angle_rad\n";
    d << std::setprecision(9);
    for (const TracePoint& p : r.trace) {
      d << p.t << ' ' << 1000.0 * p.foot_x << ' ' << 1000.0 * p.foot_y << ' ' << p.head_y << ' '
        << p.angle << '\n';
    }
    write_file_atomically(
        abs / "data" / (r.scenario + "_" + r.backend + "_" + anchoring_word(r.anchoring) + ".dat"),
        d.str());
  }

  std::ostringstream s;
  s << "# Generated by bench-physics: gnuplot " << gp((abs / "plots.gp").string()) << "\n"
    << "set terminal svg size 960,540 dynamic enhanced font 'sans,13' background '#ffffff'\n"
    << "set grid\nset key outside right top\nset xlabel 'time (s)'\n";
  std::vector<std::filesystem::path> svgs;
  const auto plot = [&](const std::string& scenario, const std::string& name,
                        const std::string& title, const std::string& ylabel, int column) {
    const auto it = by_scenario.find(scenario);
    if (it == by_scenario.end()) return;
    const std::filesystem::path svg = abs / (scenario + "_" + name + ".svg");
    svgs.push_back(svg);
    s << "\nset output " << gp(svg.string()) << "\nset title " << gp(title) << "\nset ylabel "
      << gp(ylabel) << "\nplot ";
    bool first = true;
    for (const RunResult* r : it->second) {
      const std::size_t colour =
          static_cast<std::size_t>(std::find(backends.begin(), backends.end(), r->backend) -
                                   backends.begin()) %
          std::size(kColours);
      const std::string file =
          (abs / "data" /
           (r->scenario + "_" + r->backend + "_" + anchoring_word(r->anchoring) + ".dat"))
              .string();
      s << (first ? "" : ", \\\n     ") << gp(file) << " using 1:" << column
        << " with lines lw 2 dt " << (r->anchoring ? 2 : 1) << " lc rgb '" << kColours[colour]
        << "' title " << gp(r->backend + (r->anchoring ? ", anchored" : ""));
      first = false;
    }
    s << "\n";
  };
  for (const std::string scenario : {"stand", "push", "gait"}) {
    plot(scenario, "foot_height",
         scenario + ": height of the left foot's lowest point above the ground", "foot height (mm)",
         3);
    plot(scenario, "foot_x", scenario + ": horizontal travel of the left foot (centre of mass)",
         "foot x - start (mm)", 2);
  }
  plot("drop", "head", "drop: head height (humanoid lifted 0.3 m, passive)", "head y (m)", 4);
  plot("pendulum", "angle", "pendulum: joint angle (rod released horizontal)", "angle (rad)", 5);
  s << "\nunset output\n";
  const std::filesystem::path script = abs / "plots.gp";
  if (svgs.empty()) {
    write_file_atomically(script, s.str());
    return svgs;
  }
  // gnuplot's messages go to DIR/gnuplot.log, so a failure is one line here.
  report::draw_plots(s.str(), script, abs / "gnuplot.log", svgs);
  return svgs;
}

}  // namespace gaitlab::bench

namespace gaitlab::bench {

namespace {

std::string first_line_of(const std::filesystem::path& file, const std::string& prefix) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) {
      const auto colon = line.find(':');
      std::string v = colon == std::string::npos ? line : line.substr(colon + 1);
      v.erase(0, v.find_first_not_of(" \t"));
      return v;
    }
  }
  return "unknown";
}

std::string md(const Metric& m, double scale, int precision) {
  return cell(m, scale, precision);
}

const RunResult* find_row(const std::vector<RunResult>& rows, const std::string& backend,
                          const std::string& scenario, bool anchoring) {
  for (const RunResult& r : rows) {
    if (r.backend == backend && r.scenario == scenario && r.anchoring == anchoring) return &r;
  }
  return nullptr;
}

}  // namespace

std::string to_markdown(const std::vector<RunResult>& rows, const std::string& command,
                        int repeats) {
  std::vector<std::string> backends;
  double timestep = 0.0;
  int substeps = 0;
  for (const RunResult& r : rows) {
    if (std::find(backends.begin(), backends.end(), r.backend) == backends.end()) {
      backends.push_back(r.backend);
    }
    if (r.timestep > 0.0) {
      timestep = r.timestep;
      substeps = r.substeps;
    }
  }
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;

  std::ostringstream o;
  o << "# bench-physics results\n\n"
    << "Generated by `" << command << "` on " << date
    << "; do not edit by hand (the script rewrites this file and `benchmarks/results.json`).\n\n"
    << "## Method\n\n"
    << "- Machine: " << first_line_of("/proc/cpuinfo", "model name") << ", "
    << std::thread::hardware_concurrency() << " logical cores, shared with other jobs (load "
    << "average " << std::fixed << std::setprecision(2) << load[0]
    << " when the report was written): absolute rates move with the load, so read the ratios "
    << "measured in the same run, not the steps per second.\n"
    << "- Engines: Box2D 2.4.1, ODE 0.16 (dWorldStep), Bullet 3.24 (float64), MuJoCo 2.2.2 "
       "(Euler, Newton, elliptic cone, no-slip 10), as Debian ships them; gaitlab built "
       "Release.\n"
    << "- Step: control step " << std::setprecision(4) << timestep * substeps << " s (1/60 s), "
    << substeps << " physics substeps of " << std::setprecision(6) << timestep
    << " s; the joint springs are evaluated at every substep. A \"step\" is a physics substep.\n"
    << "- Throughput (what is timed): the humanoid driven by random springs (k uniform in [0, "
       "max_stiffness], rest uniform within the joint limits, new every control step, fixed "
       "seed) for 40 s of simulated time, through gaitlab (`Simulation::step`: springs per "
       "substep, the full State read and checked per control step) and through a bare loop "
       "over the engine's own API (physics/<engine>/<engine>_bare_loop.cc: the same bodies, "
       "joints, friction and solver settings, the same spring schedule, no State). World "
       "creation and the first control step are outside the timing; the two loops alternate, "
    << repeats
    << " runs each, and the fastest run of each is kept. overhead = raw steps/s / gaitlab "
       "steps/s (the contract wants <= 1.10; below 1 means gaitlab was faster than the bare "
       "loop, within noise or because it does less, see below). The same ratio from the "
       "threads' CPU time (CLOCK_THREAD_CPUTIME_ID) is given too: it leaves out the time other "
       "jobs held the core, so on this shared machine it is the steadier figure.\n"
    << "- Other scenarios: one run each; their steps/s times the whole episode loop including "
       "the probes and is indicative only. The artefact metrics come from physics/probes.h "
       "(engine-neutral, from the State stream) and benchmarks/scenarios.cc.\n"
    << "- Not in this report: the Bullet backend's option studies (the foot skating under each "
       "BulletOptions knob, the foot anchor's rows, their speed), printed by "
       "`build/benchmarks/bullet_study`.\n\n";

  o << "## Throughput and overhead (anchoring off)\n\n"
    << "| backend | gaitlab steps/s | bare loop steps/s | overhead (raw / gaitlab) | overhead "
       "by thread CPU time | real-time factor | bare loop ends where gaitlab does |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const std::string& b : backends) {
    const RunResult* r = find_row(rows, b, "throughput", false);
    if (r == nullptr || !r->skipped.empty()) continue;
    const Metric diff = r->metric("raw_final_com_diff_m");
    o << "| " << b << " | " << md(r->steps_per_s, 1.0, 0) << " | "
      << md(r->metric("raw_steps_per_s"), 1.0, 0) << " | " << md(r->metric("overhead"), 1.0, 3)
      << " | " << md(r->metric("overhead_cpu"), 1.0, 3) << " | "
      << md(r->steps_per_s * r->timestep, 1.0, 1) << " | "
      << (diff ? (*diff == 0.0 ? std::string("bit for bit")
                               : "no: " + md(diff, 1.0, 3) + " m apart at the end")
               : std::string("-"))
      << " |\n";
  }
  o << "\nWhere the bare loop ends where gaitlab does, bit for bit, it built the very scene "
       "gaitlab built and took the very same steps, so the ratio is the cost of the layer alone "
       "(the State read-out and checks per control step, the virtual calls and spans per "
       "substep); tests/bench/scenarios_test.cc checks that per engine. Where it does not, the "
       "ratio compares two runs of the same scene and kind of motion rather than the very same "
       "run.\n\n";

  o << "## Artefacts, anchoring off\n\n"
    << "Foot slip (physics/probes.h): horizontal travel, summed over both feet, of the foot's "
       "material point under its contacts (the centroid of its contact points) between control "
       "steps in which the foot stays loaded (normal force above 5% of the weight); a foot "
       "rolling or tipping over its toe or heel is not sliding. Foot drift: the largest net "
       "horizontal displacement of a foot's centre of mass (not slip: a foot carried by a "
       "falling body drifts too). Penetration: deepest point of any body below the ground. "
       "Plane: largest |z| (3D engines). Separation: largest distance between a joint's two "
       "anchor copies.\n\n"
    << "| scenario | backend | foot slip mm | foot drift mm | bounce m/s | "
       "contact events/s | penetration mm | out of plane mm | joint separation mm | energy "
       "drift | result |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<ScenarioInfo> all_scenarios = scenarios();
  for (const ScenarioInfo& s : variant_scenarios()) all_scenarios.push_back(s);
  for (const ScenarioInfo& s : all_scenarios) {
    for (const std::string& b : backends) {
      const RunResult* r = find_row(rows, b, s.name, false);
      if (r == nullptr || !r->skipped.empty()) continue;
      o << "| " << s.name << " | " << b << " | " << md(r->metric("foot_slip_m"), 1000.0, 2) << " | "
        << md(r->metric("foot_drift_m"), 1000.0, 2) << " | "
        << md(r->metric("foot_bounce_mps"), 1.0, 3) << " | "
        << md(r->metric("contact_events_per_s"), 1.0, 2) << " | "
        << md(r->metric("max_penetration_m"), 1000.0, 2) << " | "
        << md(r->metric("out_of_plane_m"), 1000.0, 3) << " | "
        << md(r->metric("joint_separation_m"), 1000.0, 3) << " | "
        << md(r->metric("energy_drift"), 1.0, 4) << " | " << r->summary << " |\n";
    }
  }

  o << "\n## The classic scenes (anchoring off)\n\n"
    << "Scenes from the engines' own test beds and the engine-comparison literature, each "
       "against an answer computed without any engine (benchmarks/scenarios.h says how): "
       "pendulum and pendulum-large, a rod released horizontal and 10 degrees from upright, "
       "against the elliptic-integral period; double-pendulum, two rods released horizontal, "
       "against the exact equations integrated by Runge-Kutta at 1e-5 s "
       "(benchmarks/reference.h); bounce, a ball dropped 1 m, against e^2 h; stack, five boxes "
       "and a pyramid of six at rest. Energy drift is over the energy that can move (the start "
       "energy less the energy at rest), so a pendulum that stops has lost 100%. What changes "
       "each figure (the substeps, ERP, CFM, the correcting velocity, the slop) is in "
       "physics/README.md, with the commands that measure it.\n\n"
    << "| backend | pendulum energy drift | pendulum-large period error | pendulum-large "
       "energy drift | double-pendulum energy drift | leaves the exact trajectory s | rebound "
       "at e = 0, mm | rebound error e = 0.5 | rebound error e = 1 | rest depth mm | stack top "
       "sink mm | stack falls | pyramid top sink mm |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& b : backends) {
    const RunResult* p = find_row(rows, b, "pendulum", false);
    const RunResult* l = find_row(rows, b, "pendulum-large", false);
    const RunResult* d = find_row(rows, b, "double-pendulum", false);
    const RunResult* k = find_row(rows, b, "bounce", false);
    const RunResult* st = find_row(rows, b, "stack", false);
    if (p == nullptr || l == nullptr || d == nullptr || k == nullptr || st == nullptr) continue;
    const Metric diverged = d->metric("divergence_time_s");
    o << "| " << b << " | " << md(p->metric("energy_drift"), 1.0, 4) << " | "
      << md(l->metric("period_error"), 1.0, 4) << " | " << md(l->metric("energy_drift"), 1.0, 4)
      << " | " << md(d->metric("energy_drift"), 1.0, 4) << " | "
      << (diverged ? md(diverged, 1.0, 2)
                   : "never in " + std::to_string(std::lround(d->seconds)) + " s")
      << " | " << md(k->metric("rebound_m_e0"), 1000.0, 1) << " | "
      << md(k->metric("rebound_error_e5000"), 1.0, 3) << " | "
      << md(k->metric("rebound_error_e10000"), 1.0, 3) << " | "
      << md(k->metric("rest_depth_m"), 1000.0, 2) << " | "
      << md(st->metric("stack_top_sink_m"), 1000.0, 2) << " | "
      << (st->metric("stack_toppled").value_or(0.0) > 0.0 ? "yes" : "no") << " | "
      << md(st->metric("pyramid_top_sink_m"), 1000.0, 2) << " |\n";
  }

  o << "\n## Anchoring on against off\n\n"
    << "Foot slip as above. The criterion: in stand and push, slip with anchoring on is at most "
       "a tenth of slip with it off, on every backend where slip off is above 1 mm.\n\n"
    << "| scenario | backend | foot slip off mm | foot slip on mm | ratio on/off | 10x criterion "
       "| foot drift off mm | foot drift on mm | result on |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string s : {"drop", "stand", "push", "push-hard", "gait"}) {
    for (const std::string& b : backends) {
      const RunResult* off = find_row(rows, b, s, false);
      const RunResult* on = find_row(rows, b, s, true);
      if (off == nullptr || on == nullptr) continue;
      if (!on->skipped.empty()) {
        o << "| " << s << " | " << b << " | " << md(off->metric("foot_slip_m"), 1000.0, 2)
          << " | skipped | | | " << md(off->metric("foot_drift_m"), 1000.0, 2) << " | | "
          << on->skipped << " |\n";
        continue;
      }
      const Metric a = off->metric("foot_slip_m"), c = on->metric("foot_slip_m");
      std::string criterion = "-";
      if ((s == "stand" || s == "push") && a && c) {
        criterion = *a <= 0.001 ? "n/a (off <= 1 mm)" : *c <= 0.1 * *a ? "met" : "NOT MET";
      }
      o << "| " << s << " | " << b << " | " << md(a, 1000.0, 2) << " | " << md(c, 1000.0, 2)
        << " | " << (a && c && *a > 0.0 ? md(*c / *a, 1.0, 3) : std::string("-")) << " | "
        << criterion << " | " << md(off->metric("foot_drift_m"), 1000.0, 2) << " | "
        << md(on->metric("foot_drift_m"), 1000.0, 2) << " | " << on->summary << " |\n";
    }
  }

  o << "\n## Ratios between engines (anchoring off)\n\n"
    << "Each engine's figure divided by Box2D's, in the same run.\n\n"
    << "| backend | throughput steps/s | stand foot slip | push foot slip | pendulum energy "
       "drift |\n|---|---|---|---|---|\n";
  const auto ratio = [&](const std::string& b, const std::string& s, const std::string& key) {
    const RunResult* r = find_row(rows, b, s, false);
    const RunResult* base = find_row(rows, backends.empty() ? "" : backends[0], s, false);
    if (r == nullptr || base == nullptr) return std::string("-");
    const Metric v = key.empty() ? Metric(r->steps_per_s) : r->metric(key);
    const Metric w = key.empty() ? Metric(base->steps_per_s) : base->metric(key);
    if (!v || !w || *w == 0.0) return std::string("-");
    return md(*v / *w, 1.0, 3);
  };
  for (const std::string& b : backends) {
    o << "| " << b << " | " << ratio(b, "throughput", "") << " | "
      << ratio(b, "stand", "foot_slip_m") << " | " << ratio(b, "push", "foot_slip_m") << " | "
      << ratio(b, "pendulum", "energy_drift") << " |\n";
  }
  o << "\n(The first backend listed is the base. The raw numbers of every row and metric are in "
       "`benchmarks/results.json`.)\n";
  return o.str();
}

}  // namespace gaitlab::bench
