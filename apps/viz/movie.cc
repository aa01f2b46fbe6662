#include "apps/viz/movie.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "apps/viz/encoder.h"
#include "apps/viz/frame.h"
#include "control/controller.h"
#include "control/episode.h"
#include "physics/error.h"
#include "physics/registry.h"
#include "physics/simulation.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fps_text(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", fps);
  return buf;
}

// The frame rate of the tracks' control steps, rounded to a whole number when it is one up to
// the rounding of control_dt in a file (0.0166667 s is 60 frames per second).
double native_fps(const std::vector<Track>& tracks) {
  const double fps = 1.0 / tracks.front().control_dt;
  const double whole = std::round(fps);
  return std::abs(fps - whole) < 0.01 ? whole : fps;
}

// Draws every track's panel for time t, side by side from the left of cr's user space.
class Painter {
 public:
  Painter(const std::vector<Track>& tracks, const MovieOptions& options) : tracks_(tracks) {
    for (const Track& track : tracks) {
      cameras_.push_back(fit_camera(track.robot, track.states.front(), track.ground_height,
                                    options.panel_width, options.panel_height));
      grounds_.push_back([height = track.ground_height, terrain = track.terrain](double x) {
        return height + terrain.height_at(x);
      });
      starts_.push_back(robot_center_of_mass(track.robot, track.states.front()).x);
    }
  }

  void draw_panel(cairo_t* cr, std::size_t k, double t) const {
    const Track& track = tracks_[k];
    const State& state = track.state_at(t);
    FrameCaption caption;
    caption.backend = track.backend;
    caption.time = state.time;
    caption.distance = robot_center_of_mass(track.robot, state).x - starts_[k];
    if (!track.failure.empty() && &state == &track.states.back()) caption.note = track.failure;
    // On terrain the camera rises and falls with the ground under the robot.
    const double x = robot_center_of_mass(track.robot, state).x;
    const double rise = grounds_[k](x) - track.ground_height;
    draw_frame(cr, follow(cameras_[k], track.robot, state, rise), track.robot, state, grounds_[k],
               caption);
  }

  void separator(cairo_t* cr, double x, double y0, double y1) const {
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.28);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, x, y0);
    cairo_line_to(cr, x, y1);
    cairo_stroke(cr);
  }

 private:
  const std::vector<Track>& tracks_;
  std::vector<Camera> cameras_;
  std::vector<GroundProfile> grounds_;
  std::vector<double> starts_;
};

void check_tracks(const std::vector<Track>& tracks, const MovieOptions& options) {
  if (tracks.empty()) throw std::invalid_argument("nothing to render: no episode");
  for (const Track& t : tracks) {
    if (t.states.empty()) throw std::invalid_argument(t.backend + ": the episode has no state");
  }
  if (options.panel_width < 16 || options.panel_height < 16) {
    throw std::invalid_argument("a panel of " + std::to_string(options.panel_width) + "x" +
                                std::to_string(options.panel_height) +
                                " pixels is too small (at least 16x16)");
  }
}

}  // namespace

const State& Track::state_at(double t) const {
  const auto after = std::upper_bound(states.begin(), states.end(), t + 1e-9,
                                      [](double time, const State& s) { return time < s.time; });
  return after == states.begin() ? states.front() : *(after - 1);
}

namespace {
// Keeps every State of the episode for the frames.
class StateRecorder final : public EpisodeObserver {
 public:
  explicit StateRecorder(std::vector<State>& states) : states_(states) {}
  void begin(const State& initial, const StepTerms&) override { states_.push_back(initial); }
  bool observe(const EpisodeStep& step) override {
    states_.push_back(step.state);
    return true;
  }

 private:
  std::vector<State>& states_;
};
}  // namespace

Track record_track(const RobotDescription& robot, const WorldSettings& settings,
                   const std::string& backend, const ControllerFile* controller, double seconds) {
  Track track;
  track.robot = robot;
  track.backend = backend;
  track.control_dt = settings.control_dt;
  track.ground_height = settings.ground_height;
  track.terrain = settings.terrain;
  std::unique_ptr<Policy> brain;
  if (controller != nullptr) brain = make_policy(*controller, robot);
  Episode episode(track.robot, make_backend(backend));
  EpisodeSettings length;
  length.seconds = seconds;
  track.states.reserve(static_cast<std::size_t>(std::lround(seconds / settings.control_dt)) + 1);
  StateRecorder recorder(track.states);
  const EpisodeOutcome outcome = episode.run(brain.get(), settings, length, 0, {&recorder});
  if (outcome.failed) {
    if (track.states.empty()) throw SimulationError(outcome.error);
    char when[32];
    std::snprintf(when, sizeof when, "%.2f", track.states.back().time);
    track.failure = std::string("stopped at t ") + when + " s: " + outcome.error;
  }
  return track;
}

Track unrun_track(const RobotDescription& robot, const WorldSettings& settings,
                  const std::string& backend, const std::string& reason) {
  Track track;
  track.robot = robot;
  track.backend = backend;
  track.control_dt = settings.control_dt;
  track.ground_height = settings.ground_height;
  track.terrain = settings.terrain;
  State initial;
  for (const BodyDesc& b : robot.bodies) {
    initial.bodies.push_back({.x = b.position.x, .y = b.position.y, .angle = b.angle});
  }
  track.states.push_back(initial);
  track.failure = "not run: " + reason;
  return track;
}

Track track_from_trajectory(const Trajectory& trajectory) {
  Track track;
  track.robot = trajectory.robot;
  track.backend = trajectory.info.backend;
  track.control_dt = trajectory.info.control_dt;
  track.ground_height = trajectory.info.ground_height;
  track.terrain = generate_terrain(trajectory.info.terrain);
  track.states = trajectory.states;
  return track;
}

std::optional<OutputKind> output_kind(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".gif") return OutputKind::kGif;
  if (ext == ".mp4") return OutputKind::kMp4;
  if (ext == ".png") return OutputKind::kPng;
  return std::nullopt;
}

int movie_frame_count(const std::vector<Track>& tracks, double fps) {
  double duration = 0.0;
  for (const Track& t : tracks) duration = std::max(duration, t.duration());
  return static_cast<int>(std::floor(duration * fps + 1e-6)) + 1;
}

void render_movie(const std::vector<Track>& tracks, const MovieOptions& options,
                  const fs::path& out) {
  check_tracks(tracks, options);
  const std::optional<OutputKind> kind = output_kind(out);
  if (!kind) {
    throw std::invalid_argument(out.string() + ": unknown output extension '" +
                                out.extension().string() + "' (expected .gif, .mp4 or .png)");
  }
  const int w = options.panel_width, h = options.panel_height;
  const Painter painter(tracks, options);
  const auto n = static_cast<int>(tracks.size());

  if (*kind == OutputKind::kPng) {
    const int columns = std::max(1, options.filmstrip_frames);
    double duration = 0.0;
    for (const Track& t : tracks) duration = std::max(duration, t.duration());
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w * columns, h * n);
    cairo_t* cr = cairo_create(surface);
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < columns; ++col) {
        const double t = columns == 1 ? 0.0 : duration * col / (columns - 1);
        cairo_save(cr);
        cairo_translate(cr, double(col) * w, double(row) * h);
        painter.draw_panel(cr, static_cast<std::size_t>(row), t);
        cairo_restore(cr);
        if (col > 0) painter.separator(cr, double(col) * w, double(row) * h, double(row + 1) * h);
      }
      if (row > 0) {
        cairo_set_source_rgb(cr, 0.25, 0.25, 0.28);
        cairo_set_line_width(cr, 2.0);
        cairo_move_to(cr, 0.0, double(row) * h);
        cairo_line_to(cr, double(columns) * w, double(row) * h);
        cairo_stroke(cr);
      }
    }
    cairo_destroy(cr);
    const cairo_status_t status = cairo_surface_status(surface);
    if (status != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(surface);
      throw EncodeError(out.string() +
                        ": cannot draw the filmstrip: " + cairo_status_to_string(status));
    }
    try {
      write_png(out, surface);
    } catch (...) {
      cairo_surface_destroy(surface);
      throw;
    }
    cairo_surface_destroy(surface);
    return;
  }

  const double native = native_fps(tracks);
  double fps = options.fps > 0.0 ? options.fps : native;
  if (*kind == OutputKind::kGif) {
    if (options.fps > kMaxGifFps + 1e-6) {
      throw std::invalid_argument("--fps " + fps_text(fps) + ": a GIF shows at most " +
                                  fps_text(kMaxGifFps) +
                                  " frames per second (its delays are in 1/100 s, and viewers "
                                  "slow down shorter ones); use MP4 for more");
    }
    fps = std::min(fps, kMaxGifFps);
  }
  if (fps > native + 1e-6) {
    throw std::invalid_argument("--fps " + fps_text(fps) + " is above the simulation's " +
                                fps_text(native) + " frames per second (one per control step)");
  }
  VideoSpec spec;
  spec.format = *kind == OutputKind::kGif ? VideoFormat::kGif : VideoFormat::kMp4;
  spec.width = w * n;
  spec.height = h;
  spec.fps = fps;
  spec.frames = movie_frame_count(tracks, fps);
  encode_video(out, spec, [&](int index, cairo_surface_t* surface) {
    cairo_t* cr = cairo_create(surface);
    const double t = index / fps;
    for (int k = 0; k < n; ++k) {
      cairo_save(cr);
      cairo_translate(cr, double(k) * w, 0.0);
      painter.draw_panel(cr, static_cast<std::size_t>(k), t);
      cairo_restore(cr);
      if (k > 0) painter.separator(cr, double(k) * w, 0.0, h);
    }
    cairo_destroy(cr);
  });
}

}  // namespace gaitlab
