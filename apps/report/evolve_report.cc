#include "apps/report/evolve_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "apps/report/gnuplot.h"
#include "apps/report/html.h"
#include "apps/viz/frame.h"
#include "apps/viz/movie.h"
#include "control/controller_file.h"
#include "evolution/fitness.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace gaitlab::report {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLogHeader = "generation,stage,best,median,mean,worst,evaluations,wall_s";

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t at = line.find(sep, from);
    out.push_back(line.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) return out;
    from = at + 1;
  }
}

double to_double(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);  // also "inf", "-inf", "nan"
  if (end == s.c_str()) return std::numeric_limits<double>::quiet_NaN();
  return v;
}

// Complete lines (ending in '\n') after the header.
std::vector<std::string> complete_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;
    lines.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return lines;
}

// A number for a table cell: 4 significant decimals, "-inf" etc. as they are.
std::string cell(double v, int precision = 3) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << v;
  return o.str();
}

std::string gnuplot_number(double v) {
  if (!std::isfinite(v)) return "?";
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  std::ostringstream o;
  if (s >= 3600) o << s / 3600 << " h ";
  if (s >= 60) o << (s / 60) % 60 << " min ";
  o << s % 60 << " s";
  return o.str();
}

// "simple, pool 60", "sep-cmaes, lambda 28", "openai-es, population 60": the algorithm and
// its samples per generation.
std::string algorithm_text(const AlgorithmConfig& a) {
  const std::string name(to_string(a.name));
  switch (a.name) {
    case Algorithm::kSepCmaes:
      return name + ", lambda " +
             (a.sep_cmaes.lambda == 0 ? "4 + floor(3 ln n)" : std::to_string(a.sep_cmaes.lambda));
    case Algorithm::kOpenAiEs:
      return name + ", population " + std::to_string(a.openai_es.population);
    case Algorithm::kSimple:
      break;
  }
  return name + ", pool " + std::to_string(a.simple.pool);
}

}  // namespace

std::vector<GenerationRow> read_run_log(const fs::path& dir) {
  const std::vector<std::string> lines = complete_lines(read_file(dir / "log.csv"));
  if (lines.empty() || lines[0] != kLogHeader) {
    throw Error((dir / "log.csv").string() + ": not an evolve log");
  }
  std::vector<GenerationRow> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i], ',');
    if (f.size() != 8) continue;
    GenerationRow r;
    r.generation = std::atoi(f[0].c_str());
    r.stage = f[1];
    r.best = to_double(f[2]);
    r.median = to_double(f[3]);
    r.mean = to_double(f[4]);
    r.worst = to_double(f[5]);
    r.evaluations = std::strtoull(f[6].c_str(), nullptr, 10);
    r.wall_s = to_double(f[7]);
    rows.push_back(r);
  }
  if (fs::exists(dir / "report.csv")) {
    const std::vector<std::string> report = complete_lines(read_file(dir / "report.csv"));
    for (std::size_t i = 1; i < report.size(); ++i) {
      const std::vector<std::string> f = split(report[i], ',');
      if (f.size() != 3) continue;
      const int g = std::atoi(f[0].c_str());
      for (GenerationRow& r : rows) {
        if (r.generation == g) {
          r.median_genome = to_double(f[1]);
          r.failed = std::atoi(f[2].c_str());
        }
      }
    }
  }
  return rows;
}

void write_fitness_plot(const fs::path& dir_in, const std::vector<GenerationRow>& rows) {
  const fs::path dir = fs::absolute(dir_in);
  if (rows.empty()) throw Error("no generation in the log yet: nothing to plot");

  std::ostringstream data;
  data << "# generation best median mean (from log.csv; ? = no finite value)\n";
  for (const GenerationRow& r : rows) {
    data << r.generation << ' ' << gnuplot_number(r.best) << ' ' << gnuplot_number(r.median) << ' '
         << gnuplot_number(r.mean) << '\n';
  }
  write_file_atomically(dir / "fitness.dat", data.str());

  // Where the stage changes (the first generation of a new stage).
  std::vector<std::pair<int, std::string>> boundaries;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].stage != rows[i - 1].stage)
      boundaries.emplace_back(rows[i].generation, rows[i].stage);
  }
  const int first = rows.front().generation, last = rows.back().generation;

  const fs::path svg = dir / "fitness.svg", png = dir / "fitness.png";
  // Two panels over the same generations: the best of the pool, and its median and mean (the
  // walk stage's falls pull those down by hundreds, which would flatten the best's curve).
  std::ostringstream s;
  s << "# Generated by evolve from log.csv (via fitness.dat); run `gnuplot fitness.gp` in the run\n"
    << "# folder to draw it again.\n"
    << "set datafile missing '?'\n"
    << "set grid\nset key top right opaque box\nset ylabel 'fitness'\n"
    << "set xrange [" << first - 0.5 << ":" << std::max(last, first + 1) + 0.5 << "]\n";
  s << "set label 1 " << gnuplot_string(rows.front().stage) << " at graph 0.01, graph 0.92 left "
    << "tc rgb '#555555'\n";
  int n = 2;
  for (const auto& [g, stage] : boundaries) {
    s << "set arrow " << n << " from " << g - 0.5 << ", graph 0 to " << g - 0.5
      << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#777777'\n"
      << "set label " << n << " " << gnuplot_string(stage + " from generation " + std::to_string(g))
      << " at " << g - 0.5 << ", graph 0.92 offset 0.6,0 left tc rgb '#555555'\n";
    ++n;
  }
  const std::string data_file = gnuplot_string((dir / "fitness.dat").string());
  const std::string title = gnuplot_string(
      "Fitness per generation (stand stage: seconds standing; walk stage: distance, penalties "
      "and bonuses)");
  const std::string plot =
      "set multiplot layout 2,1 title " + title +
      "\nset title 'best of the pool'\nunset xlabel\n"
      "plot " +
      data_file +
      " using 1:2 with linespoints lw 2 pt 7 ps 0.5 lc rgb '#1f77b4' title 'best'\n"
      "set title 'median and mean of the pool'\nset xlabel 'generation'\n"
      "plot " +
      data_file +
      " using 1:3 with linespoints lw 2 pt 7 ps 0.5 lc rgb '#ff7f0e' title 'median', \\\n"
      "     '' using 1:4 with lines lw 1.5 dt 2 lc rgb '#2ca02c' title 'mean'\n"
      "unset multiplot\n";
  s << "\nset terminal svg size 960,640 dynamic enhanced font 'sans,13' background '#ffffff'\n"
    << "set output " << gnuplot_string(svg.string()) << "\n"
    << plot << "set output\n"
    << "\nset terminal pngcairo size 960,640 enhanced font 'sans,11' background '#ffffff'\n"
    << "set output " << gnuplot_string(png.string()) << "\n"
    << plot << "set output\n";
  const fs::path plots[] = {svg, png};
  draw_plots(s.str(), dir / "fitness.gp", dir / "gnuplot.log", plots);
}

RunFacts facts_of(const RunProgress& progress) {
  RunFacts f;
  f.dir = progress.dir;
  f.robot_file = progress.robot_file;
  f.backend = progress.backend;
  f.config = progress.config;
  f.robot = progress.robot;
  f.generation = progress.generation;
  f.generations = progress.generations;
  return f;
}

WalkMovie write_best_gif(const RunFacts& run, double seconds) {
  const ControllerFile controller = load_controller(run.dir / "best.controller.toml", run.robot);
  const WorldSettings settings = world_settings(run.config, run.robot);
  const Track track = record_track(run.robot, settings, run.backend, &controller, seconds);
  MovieOptions movie;
  movie.panel_width = 480;
  movie.panel_height = 270;
  movie.fps = 20.0;  // 10 s: about 1 MB of GIF
  WalkMovie out;
  out.gif = run.dir / "best.gif";
  out.seconds = track.duration();
  out.distance = robot_center_of_mass(track.robot, track.states.back()).x -
                 robot_center_of_mass(track.robot, track.states.front()).x;
  out.failure = track.failure;
  render_movie({track}, movie, out.gif);
  return out;
}

void write_run_report(const RunFacts& run, const std::vector<GenerationRow>& rows,
                      const std::optional<WalkMovie>& movie) {
  const EvolutionConfig& c = run.config;
  Page page("Evolution: " + run.robot.name + " on " + run.backend);
  const int done = run.generation + 1;
  std::string status;
  switch (run.status) {
    case RunFacts::Status::kComplete:
      status = "Complete: " + std::to_string(done) + " of " + std::to_string(run.generations) +
               " generations.";
      break;
    case RunFacts::Status::kStopped:
      status = "Stopped after " + std::to_string(done) + " of " + std::to_string(run.generations) +
               " generations; evolve --resume continues the run (and rewrites this page).";
      break;
    case RunFacts::Status::kRunning:
      status = "Running: " + std::to_string(done) + " of " + std::to_string(run.generations) +
               " generations done. This page is rewritten every " +
               std::to_string(std::max(run.plot_every, 1)) +
               " generations; the movie of the best controller is made at the end.";
      break;
  }
  page.html("<p class=\"" +
            std::string(run.status == RunFacts::Status::kComplete ? "note" : "warn") + "\">" +
            escape(status) + "</p>");

  const GenerationRow* last = rows.empty() ? nullptr : &rows.back();
  std::string facts = "<dl class=\"facts\">\n";
  const auto fact = [&](const std::string& k, const std::string& v) {
    facts += "<dt>" + escape(k) + "</dt><dd>" + escape(v) + "</dd>\n";
  };
  fact("Run folder", fs::absolute(run.dir).string());
  fact("Robot", run.robot.name + " (" + run.robot_file.string() + ")");
  fact("Backend", run.backend);
  fact("Seed", std::to_string(c.seed));
  std::string network = "hidden";
  for (int h : c.network.hidden) {
    network += ' ';
    network += std::to_string(h);
  }
  network += ", " + std::string(to_string(c.network.activation)) + ", features " +
             std::string(to_string(c.network.features)) + (c.network.mirrored ? ", mirrored" : "");
  fact("Network", network);
  fact("Algorithm", algorithm_text(c.algorithm));
  fact("Episodes", cell(c.episode.seconds, 1) + " s simulated each, " +
                       std::to_string(c.episode.episodes) + " per genome");
  fact("Stages", "stand for generations 0-" + std::to_string(c.fitness.stand_generations - 1) +
                     ", then walk");
  if (last != nullptr) {
    fact("Last generation", std::to_string(last->generation) + " (" + last->stage + ")");
    fact("Best fitness", cell(last->best));
    fact("Median fitness of the pool", cell(last->median));
    if (last->median_genome) fact("Median genome's fitness", cell(*last->median_genome));
    fact("Episodes run", std::to_string(last->evaluations));
    fact("Wall time", duration_text(last->wall_s));
  }
  facts += "</dl>";
  page.html(facts);

  page.heading(2, "Fitness");
  if (fs::exists(run.dir / "fitness.svg")) {
    page.svg_figure(read_file(run.dir / "fitness.svg"),
                    "Best, median and mean fitness of the pool in each generation (log.csv), "
                    "the best above, median and mean below; the dashed line marks where the "
                    "stage changes. Also fitness.png and "
                    "fitness.gp (the gnuplot script) in the run folder.");
  } else {
    page.paragraph("No fitness plot yet (it needs gnuplot and at least one generation).");
  }

  page.heading(2, "The best controller");
  if (movie) {
    std::ostringstream caption;
    caption << "best.controller.toml (the best genome of generation " << run.generation
            << ") replayed for " << cell(movie->seconds, 1) << " s on " << run.backend
            << " from the start pose, on flat ground, without noise: the centre of mass moved "
            << cell(movie->distance, 2) << " m forward.";
    if (!movie->failure.empty()) caption << " The episode " << movie->failure << ".";
    page.image_figure("image/gif", read_file(movie->gif),
                      "The best controller of the run, walking (animated)", caption.str());
  } else if (run.status == RunFacts::Status::kComplete) {
    page.paragraph("No movie (evolve --gif-seconds 0, or it could not be made: see the warnings).");
  } else {
    page.paragraph("The movie is made when the run completes.");
  }

  page.heading(2, "Generations");
  Table t;
  t.header = {"generation", "stage",         "best",    "median",   "mean",
              "worst",      "median genome", "blew up", "episodes", "wall s"};
  t.numeric = {true, false, true, true, true, true, true, true, true, true};
  const std::size_t step = rows.size() > 100 ? (rows.size() + 99) / 100 : 1;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i % step != 0 && i + 1 != rows.size() && !(i > 0 && rows[i].stage != rows[i - 1].stage)) {
      continue;
    }
    const GenerationRow& r = rows[i];
    t.rows.push_back({std::to_string(r.generation), r.stage, cell(r.best), cell(r.median),
                      cell(r.mean), cell(r.worst), r.median_genome ? cell(*r.median_genome) : "-",
                      r.failed ? std::to_string(*r.failed) : "-", std::to_string(r.evaluations),
                      cell(r.wall_s, 1)});
  }
  if (step > 1) {
    page.paragraph("Every " + std::to_string(step) +
                   "th generation, the first of each stage and the last (all of them are in "
                   "log.csv and report.csv).");
  }
  page.table(t);

  page.heading(2, "Config");
  page.paragraph("The resolved config (config.toml in the run folder):");
  page.preformatted(to_toml(c));
  page.paragraph(
      "Files in the run folder: config.toml, log.csv, report.csv, best.controller.toml, "
      "median.controller.toml, checkpoint.bin; and, made from them for this page: fitness.svg, "
      "fitness.png, fitness.dat, fitness.gp, best.gif, report.html.");
  page.write(run.dir / "report.html");
}

EvolveReporter::EvolveReporter(const ReporterOptions& options, std::ostream& warnings)
    : options_(options), warnings_(warnings) {}

EvolveReporter::~EvolveReporter() {
  join_worker();
}

void EvolveReporter::join_worker() {
  if (worker_.joinable()) worker_.join();
}

void EvolveReporter::warn(const std::string& what) {
  const std::lock_guard<std::mutex> lock(warn_mutex_);
  warnings_ << "evolve: warning: " << what << "\n" << std::flush;
}

void EvolveReporter::refresh(const RunFacts& run, bool with_movie) {
  std::vector<GenerationRow> rows;
  try {
    rows = read_run_log(run.dir);
  } catch (const std::exception& e) {
    warn(std::string("report: ") + e.what());
    return;
  }
  try {
    write_fitness_plot(run.dir, rows);
  } catch (const std::exception& e) {
    warn(std::string("fitness plot: ") + e.what());
  }
  if (with_movie) {
    try {
      movie_ = write_best_gif(run, options_.gif_seconds);
    } catch (const std::exception& e) {
      warn(std::string("best.gif: ") + e.what());
    }
  }
  try {
    write_run_report(run, rows, movie_);
  } catch (const std::exception& e) {
    warn(std::string("report.html: ") + e.what());
  }
}

void EvolveReporter::generation_done(const RunProgress& progress) {
  if (options_.plot_every <= 0 || (progress.generation + 1) % options_.plot_every != 0) return;
  if (worker_busy_.load()) return;  // the last refresh is still drawing: skip this one
  join_worker();
  RunFacts run = facts_of(progress);
  run.plot_every = options_.plot_every;
  worker_busy_.store(true);
  worker_ = std::thread([this, run = std::move(run)] {
    refresh(run, false);
    worker_busy_.store(false);
  });
}

void EvolveReporter::run_ended(const RunProgress& progress, bool complete) {
  join_worker();
  RunFacts run = facts_of(progress);
  run.plot_every = options_.plot_every;
  run.status = complete ? RunFacts::Status::kComplete : RunFacts::Status::kStopped;
  if (run.generation < 0) return;  // nothing ran: nothing to show
  refresh(run, complete && options_.gif_seconds > 0.0);
}

}  // namespace gaitlab::report
