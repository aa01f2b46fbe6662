// render: draws a robot as it moved, frame by frame, into an animated GIF, an MP4 or a PNG
// filmstrip; from a trajectory file (simulate --trajectory), or by simulating a robot, passive
// or driven by a controller, on one backend or on every backend side by side.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/viz/frame.h"
#include "apps/viz/movie.h"
#include "apps/viz/trajectory.h"
#include "control/controller_file.h"
#include "physics/error.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "util/error.h"
#include "util/interrupt.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::vector<std::string> trajectories;
  std::string robot;
  std::string controller;
  std::string backend;
  double seconds = 0.0;
  bool anchoring = false;
  TerrainParams terrain;
  std::vector<std::string> engine_options;  // --engine-option ENGINE.KEY=VALUE
  std::string out;
  MovieOptions movie;
};

void run(const Options& o) {
  std::vector<Track> tracks;
  if (!o.trajectories.empty()) {
    for (const std::string& file : o.trajectories) {
      tracks.push_back(track_from_trajectory(read_trajectory(file)));
    }
  } else {
    const RobotDescription robot = load_robot(o.robot);
    WorldSettings settings = world_for(robot);
    apply_engine_options(o.engine_options, settings);
    settings.anchoring.enabled = o.anchoring;
    apply_terrain(o.terrain, settings);
    std::optional<ControllerFile> controller;
    if (!o.controller.empty()) controller = load_controller(o.controller, robot);
    const std::vector<std::string> backends =
        o.backend == "all" ? backend_names() : std::vector<std::string>{o.backend};
    for (const std::string& backend : backends) {
      try {
        tracks.push_back(
            record_track(robot, settings, backend, controller ? &*controller : nullptr, o.seconds));
      } catch (const SimulationError& e) {
        // With every backend, one that cannot run this world still gets its panel, saying why.
        if (o.backend != "all") throw;
        std::cerr << "render: warning: " << e.what() << "; its panel shows the initial pose\n";
        tracks.push_back(unrun_track(robot, settings, backend, e.what()));
      }
    }
  }
  render_movie(tracks, o.movie, o.out);
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  using namespace gaitlab;
  Options o;
  CLI::App app{
      "Draw a robot as it moved, frame by frame, as an animated GIF, an MP4 or a PNG "
      "filmstrip: from trajectory files (simulate --trajectory), or by simulating a "
      "robot, passive or with a controller, on one backend or on all of them side by "
      "side.",
      "render"};
  CLI::Option* trajectory =
      app.add_option("--trajectory", o.trajectories,
                     "Trajectory file(s) written by simulate --trajectory; several are drawn "
                     "side by side")
          ->check(CLI::ExistingFile);
  CLI::Option* robot = app.add_option("--robot", o.robot, "Robot or scene file (TOML) to simulate")
                           ->check(CLI::ExistingFile);
  CLI::Option* controller =
      app.add_option("--controller", o.controller,
                     "Controller file (from evolve or learn); without it the robot is passive")
          ->check(CLI::ExistingFile);
  CLI::Option* backend = add_backend_option(app, o.backend, true)->required(false);
  // Every state of the episode is held for the frames: an hour of them is 216,000 frames.
  CLI::Option* seconds = add_seconds_option(
      app, o.seconds, "Simulated time in seconds (at most 3600: the movie's states are in memory)",
      3600.0);
  CLI::Option* anchoring = add_anchoring_option(app, o.anchoring);
  add_engine_options(app, o.engine_options);
  add_terrain_options(app, o.terrain);
  app.add_option("--out", o.out, "Output file: .gif, .mp4 or .png (a filmstrip)")
      ->required()
      ->check(writable_file())
      ->check(CLI::Validator(
          [](std::string& path) -> std::string {
            if (output_kind(path)) return "";
            return "unknown output extension '" + fs::path(path).extension().string() +
                   "' (expected .gif, .mp4 or .png)";
          },
          "FILE.gif|.mp4|.png"));
  app.add_option("--fps", o.movie.fps,
                 "Frames per second of a video (default: the control rate, 60, or 50 for a "
                 "GIF, the most a GIF can show; lower values subsample; at most 1000)")
      ->check(positive_up_to(1000.0));
  app.add_option("--width", o.movie.panel_width, "Width of one panel in pixels (default 640)")
      ->check(CLI::Range(16, 8192));
  app.add_option("--height", o.movie.panel_height, "Height of a panel in pixels (default 360)")
      ->check(CLI::Range(16, 8192));
  app.add_option("--frames", o.movie.filmstrip_frames,
                 "PNG filmstrip: frames per episode, evenly spaced (default 6)")
      ->check(CLI::Range(1, 100));
  for (CLI::Option* opt :
       {robot, controller, backend, seconds, anchoring, app.get_option("--terrain-amplitude"),
        app.get_option("--terrain-seed")}) {
    trajectory->excludes(opt);
  }
  controller->needs(robot);
  robot->needs(backend);
  robot->needs(seconds);
  backend->needs(robot);
  app.callback([&] {
    if (o.trajectories.empty() && o.robot.empty()) {
      throw CLI::RequiredError("--trajectory FILE, or --robot FILE --backend NAME --seconds T,");
    }
  });
  // Ctrl-C stops the work between frames and removes the temporary files (the movie and its
  // palette beside --out; ffmpeg writes only those), instead of leaving them behind.
  const CatchInterrupts catch_interrupts;
  const int status = run_program(app, argc, argv, [&] { run(o); });
  release_drawing_caches();
  return status;
}
