#include "benchmarks/report.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "util/atomic_file.h"

extern char** environ;

namespace gaitlab::bench {

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, end);
}

std::string number(const Metric& m) {
  return m ? number(*m) : "null";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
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
      << "  " << std::setw(10) << "scenario"
      << " " << std::setw(4) << "anch" << std::right << std::setw(10) << "steps/s" << std::setw(10)
      << "slip mm" << std::setw(10) << "bounce" << std::setw(9) << "events/s" << std::setw(9)
      << "pen mm" << std::setw(9) << "plane mm" << std::setw(9) << "sep mm"
      << "  "
      << "result\n";
  for (const RunResult& r : rows) {
    out << std::left << std::setw(7) << r.backend << "  " << std::setw(10) << r.scenario << " "
        << std::setw(4) << anchoring_word(r.anchoring) << std::right;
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
  std::ostringstream o;
  o << "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RunResult& r = rows[i];
    const bool run = r.skipped.empty();
    o << (i == 0 ? "\n" : ",\n") << "  {\"backend\": " << quoted(r.backend)
      << ", \"scenario\": " << quoted(r.scenario)
      << ", \"anchoring\": " << (r.anchoring ? "true" : "false")
      << ", \"skipped\": " << (run ? "null" : quoted(r.skipped))
      << ", \"timestep\": " << number(r.timestep) << ", \"substeps\": " << r.substeps
      << ", \"seconds\": " << number(r.seconds) << ", \"steps\": " << r.steps
      << ", \"wall_s\": " << (run ? number(r.wall_s) : "null")
      << ", \"steps_per_s\": " << (run ? number(r.steps_per_s) : "null");
    if (r.scenario == "throughput") {
      o << ", \"raw_steps_per_s\": " << number(r.metric("raw_steps_per_s"))
        << ", \"overhead\": " << number(r.metric("overhead"));
    }
    o << ",\n   \"metrics\": {";
    for (std::size_t k = 0; k < r.metrics.size(); ++k) {
      o << (k == 0 ? "" : ", ") << quoted(r.metrics[k].first) << ": "
        << number(r.metrics[k].second);
    }
    o << "}}";
  }
  o << "\n]\n";
  return o.str();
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
      o << ',' << (m && std::isfinite(*m) ? number(*m) : "");
    }
    o << '\n';
  }
  return o.str();
}

namespace {

std::optional<std::filesystem::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path p = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

// gnuplot's own strings: single-quoted, with ' doubled.
std::string gp(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

}  // namespace

void require_gnuplot() {
  if (!find_on_path("gnuplot")) {
    throw std::runtime_error(
        "--plots needs gnuplot on PATH (Debian package gnuplot-nox; scripts/setup installs it)");
  }
}

std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const std::vector<RunResult>& rows) {
  const auto gnuplot = find_on_path("gnuplot");
  if (!gnuplot) require_gnuplot();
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
  write_file_atomically(script, s.str());
  if (svgs.empty()) return svgs;

  // gnuplot's messages go to DIR/gnuplot.log, so a failure is one line here.
  const std::string log = (abs / "gnuplot.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const std::string program = gnuplot->string(), arg = script.string();
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(arg.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("could not start gnuplot (" + program + ")");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    for (const auto& svg : svgs) std::filesystem::remove(svg);
    throw std::runtime_error("gnuplot failed on " + script.string() + " (see " + log + ")");
  }
  return svgs;
}

}  // namespace gaitlab::bench
