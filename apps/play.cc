// play: the robot live in a window, at real time, on any backend, with the controllers given
// taking turns at a key press: the seed paper's walk-then-jump-at-a-key. The episode is the
// one episode loop (control/episode.h) with a SwitchingPolicy acting and a LiveView observing:
// after every control step the view keeps to real time, draws a frame when one is due (as
// render draws them, apps/viz/frame.h) and answers the keys.
//
// Keys: 1..9 hand control to the controllers in order (one line on stdout at each hand-over),
// space pause, r reset, arrow keys push the robot, b the next backend (restarting the
// episode), + / - the simulation speed, s a screenshot, Esc (or closing the window) quits.
#include <SDL2/SDL.h>
#include <cairo.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "apps/cli.h"
#include "apps/viz/encoder.h"
#include "apps/viz/frame.h"
#include "control/controller_file.h"
#include "control/episode.h"
#include "control/switching_policy.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "util/error.h"
#include "util/format.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string robot;
  std::string backend;
  std::vector<std::string> controllers;  // NAME=FILE
  bool anchoring = false;
  TerrainParams terrain;
  std::vector<std::string> engine_options;
  double speed = 1.0;
  int width = 960;
  int height = 540;
  std::string screenshots = ".";
};

// A push from an arrow key: this force (N per kg of the robot, along the key's direction) on
// the heaviest body for kPushSeconds, a change of the robot's speed of about 0.5 m/s.
constexpr double kPushPerKg = 5.0;
constexpr double kPushSeconds = 0.1;
constexpr double kFrameSeconds = 1.0 / 60.0;
constexpr double kMinSpeed = 1.0 / 16.0;
constexpr double kMaxSpeed = 16.0;

// What the user asked that ends the episode.
enum class Ending { kNone, kReset, kNextBackend, kQuit };

// The window: an SDL window showing a Cairo image surface, and its title.
class Window {
  static inline const std::string kRenderInstead = "run simulate --switch and render instead";
  // The display the environment names ("DISPLAY=:1"), or "" if none.
  static std::string display() {
    for (const char* v : {"DISPLAY", "WAYLAND_DISPLAY"}) {
      const char* value = std::getenv(v);
      if (value != nullptr && *value != '\0') return std::string(v) + "=" + value;
    }
    return "";
  }

 public:
  Window(int width, int height) {
    const bool chosen = std::getenv("SDL_VIDEODRIVER") != nullptr;
    const std::string named = display();
    if (!chosen && named.empty()) {
      throw Error("cannot open a window: no display (DISPLAY is not set): set it, or " +
                  kRenderInstead);
    }
    // Only the named display's driver, unless the user chose one (SDL_VIDEODRIVER): failing to
    // reach it, SDL would try the others (Wayland's says so on stderr) and end on one that
    // draws nowhere (offscreen), a window no one sees.
    if (!chosen) {
      SDL_SetHint(SDL_HINT_VIDEODRIVER, named.starts_with("DISPLAY=") ? "x11" : "wayland");
    }
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
      if (chosen) throw Error(std::string("cannot open a window: ") + SDL_GetError());
      throw Error("cannot open a window: cannot reach the display (" + named + ": " +
                  SDL_GetError() + "): start it or name one that runs, or " + kRenderInstead);
    }
    window_ = SDL_CreateWindow("gaitlab play", SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED,
                               width, height, 0);
    if (window_ != nullptr) renderer_ = SDL_CreateRenderer(window_, -1, 0);
    if (renderer_ != nullptr) {
      texture_ = SDL_CreateTexture(renderer_, SDL_PIXELFORMAT_ARGB8888, SDL_TEXTUREACCESS_STREAMING,
                                   width, height);
    }
    if (texture_ == nullptr) {
      const std::string why = SDL_GetError();
      close();
      throw Error("cannot open a window: " + why);
    }
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cr_ = cairo_create(surface_);
  }
  ~Window() { close(); }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  cairo_t* cairo() { return cr_; }
  cairo_surface_t* surface() { return surface_; }

  void show() {
    cairo_surface_flush(surface_);
    SDL_UpdateTexture(texture_, nullptr, cairo_image_surface_get_data(surface_),
                      cairo_image_surface_get_stride(surface_));
    SDL_RenderClear(renderer_);
    SDL_RenderCopy(renderer_, texture_, nullptr, nullptr);
    SDL_RenderPresent(renderer_);
  }
  void set_title(const std::string& title) {
    if (title == title_) return;
    title_ = title;
    SDL_SetWindowTitle(window_, title.c_str());
  }

 private:
  void close() {
    if (cr_ != nullptr) cairo_destroy(cr_);
    if (surface_ != nullptr) cairo_surface_destroy(surface_);
    if (texture_ != nullptr) SDL_DestroyTexture(texture_);
    if (renderer_ != nullptr) SDL_DestroyRenderer(renderer_);
    if (window_ != nullptr) SDL_DestroyWindow(window_);
    cr_ = nullptr;
    surface_ = nullptr;
    texture_ = nullptr;
    renderer_ = nullptr;
    window_ = nullptr;
    SDL_Quit();
  }

  SDL_Window* window_ = nullptr;
  SDL_Renderer* renderer_ = nullptr;
  SDL_Texture* texture_ = nullptr;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  std::string title_;
};

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// The body an arrow key pushes: the heaviest that moves (the torso of the humanoid).
int heaviest_body(const RobotDescription& robot) {
  int best = -1;
  for (int b = 0; b < static_cast<int>(robot.bodies.size()); ++b) {
    const BodyDesc& body = robot.bodies[static_cast<std::size_t>(b)];
    if (!body.fixed &&
        (best < 0 || body.mass.mass > robot.bodies[static_cast<std::size_t>(best)].mass.mass))
      best = b;
  }
  return std::max(best, 0);
}

// What stays from one episode to the next: the speed, the controller in control, the count
// of screenshots.
struct Session {
  double speed = 1.0;
  int in_control = 0;
  int screenshots = 0;
};

// The episode's observer: real time, frames, keys.
class LiveView final : public EpisodeObserver {
 public:
  LiveView(const Options& o, const RobotDescription& robot, Simulation& sim,
           SwitchingPolicy& policy, Window& window, Session& session, std::string backend)
      : options_(o),
        robot_(robot),
        sim_(sim),
        policy_(policy),
        window_(window),
        session_(session),
        backend_(std::move(backend)),
        pushed_body_(heaviest_body(robot)),
        push_force_(kPushPerKg * robot.total_mass()),
        ground_(sim.settings()) {}

  Ending ending() const { return ending_; }

  // After an episode that a SimulationError ended: shows its last State, saying why, until a
  // key ends the wait (r, b, Esc).
  void hold(const State& state, const std::string& why) {
    note_ = why;
    while (ending_ == Ending::kNone) {
      handle_events(state);
      draw(state);
      std::this_thread::sleep_for(frame_duration());
    }
  }

  void begin(const State& initial, const StepTerms&) override {
    if (session_.in_control != 0) policy_.select(session_.in_control);
    camera_ = fit_camera(robot_, initial, ground_.ground_height, options_.width, options_.height);
    start_x_ = robot_center_of_mass(robot_, initial).x;
    rebase(initial.time);
    draw(initial);
  }

  bool observe(const EpisodeStep& step) override {
    if (push_steps_ > 0 && --push_steps_ == 0) sim_.backend().set_external_force(pushed_body_, {});
    while (ending_ == Ending::kNone) {
      handle_events(step.state);
      const auto now = Clock::now();
      if (now - last_frame_ >= std::chrono::duration<double>(kFrameSeconds)) draw(step.state);
      if (paused_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      const auto due =
          wall_origin_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                             (step.state.time - sim_origin_) / session_.speed));
      if (now >= due) {
        // An engine slower than the speed asked: go on at its pace rather than catch up later.
        if (now - due > std::chrono::milliseconds(250)) rebase(step.state.time);
        break;
      }
      std::this_thread::sleep_until(std::min(due, last_frame_ + frame_duration()));
    }
    return ending_ == Ending::kNone;
  }

 private:
  static Clock::duration frame_duration() {
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(kFrameSeconds));
  }
  void rebase(double sim_time) {
    wall_origin_ = Clock::now();
    sim_origin_ = sim_time;
  }

  void handle_events(const State& state) {
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
      if (e.type == SDL_QUIT) ending_ = Ending::kQuit;
      if (e.type == SDL_KEYDOWN && e.key.repeat == 0) key(e.key.keysym.sym, state);
    }
  }

  void key(SDL_Keycode k, const State& state) {
    if (k >= SDLK_1 && k <= SDLK_9) {
      hand_over(static_cast<int>(k - SDLK_1), state.time);
    } else if (k == SDLK_SPACE) {
      paused_ = !paused_;
      rebase(state.time);
    } else if (k == SDLK_r) {
      ending_ = Ending::kReset;
    } else if (k == SDLK_b) {
      ending_ = Ending::kNextBackend;
    } else if (k == SDLK_ESCAPE) {
      ending_ = Ending::kQuit;
    } else if (k == SDLK_PLUS || k == SDLK_EQUALS || k == SDLK_KP_PLUS) {
      set_speed(session_.speed * 2.0, state.time);
    } else if (k == SDLK_MINUS || k == SDLK_KP_MINUS) {
      set_speed(session_.speed / 2.0, state.time);
    } else if (k == SDLK_s) {
      screenshot();
    } else if (k == SDLK_LEFT || k == SDLK_RIGHT || k == SDLK_UP || k == SDLK_DOWN) {
      const Vec2 direction = k == SDLK_LEFT    ? Vec2{-1.0, 0.0}
                             : k == SDLK_RIGHT ? Vec2{1.0, 0.0}
                             : k == SDLK_UP    ? Vec2{0.0, 1.0}
                                               : Vec2{0.0, -1.0};
      sim_.backend().set_external_force(pushed_body_,
                                        {push_force_ * direction.x, push_force_ * direction.y});
      push_steps_ = std::max(1, static_cast<int>(kPushSeconds / sim_.settings().control_dt + 0.5));
    }
  }

  void hand_over(int index, double time) {
    if (index >= policy_.size() || index == session_.in_control) return;
    policy_.select(index);
    session_.in_control = index;
    std::cout << "control: " << policy_.name(index) << " at " << fixed(time, 2) << " s"
              << std::endl;
  }

  void set_speed(double speed, double time) {
    session_.speed = std::clamp(speed, kMinSpeed, kMaxSpeed);
    rebase(time);
  }

  void screenshot() {
    const fs::path path = fs::path(options_.screenshots) /
                          ("play-" + std::to_string(++session_.screenshots) + ".png");
    write_png(path, window_.surface());
    std::cout << "screenshot: " << path.string() << std::endl;
  }

  // The heads-up line under the frame's caption (which gives the engine, the time and the
  // distance): who is in control, the speed, a pause.
  std::string heads_up() const {
    std::ostringstream s;
    s << policy_.name(session_.in_control) << " in control (" << session_.in_control + 1 << "/"
      << policy_.size() << ")";
    if (session_.speed != 1.0) s << ", speed " << format_double(session_.speed) << "x";
    if (paused_) s << ", paused";
    if (!note_.empty()) s << ", " << note_;
    return s.str();
  }

  void draw(const State& state) {
    last_frame_ = Clock::now();
    const double x = robot_center_of_mass(robot_, state).x;
    const double rise = ground_.height_at(x) - ground_.ground_height;
    FrameCaption caption;
    caption.backend = backend_;
    caption.time = state.time;
    caption.distance = x - start_x_;
    caption.note = heads_up();
    draw_frame(
        window_.cairo(), follow(camera_, robot_, state, rise), robot_, state,
        [this](double gx) { return ground_.height_at(gx); }, caption);
    window_.show();
    // The title says it all, for a window manager's list (and for scripts: xdotool).
    window_.set_title("gaitlab play: " + caption.note + " on " + backend_ + ", " +
                      fixed(state.time, 1) + " s, " + fixed(caption.distance, 2) + " m");
  }

  // The ground's height, flat or the terrain.
  struct Ground {
    explicit Ground(const WorldSettings& s) : ground_height(s.ground_height), terrain(s.terrain) {}
    double height_at(double x) const { return ground_height + terrain.height_at(x); }
    double ground_height;
    Terrain terrain;
  };

  const Options& options_;
  const RobotDescription& robot_;
  Simulation& sim_;
  SwitchingPolicy& policy_;
  Window& window_;
  Session& session_;
  std::string backend_;
  int pushed_body_;
  double push_force_;
  Ground ground_;
  Camera camera_;
  double start_x_ = 0.0;
  Clock::time_point wall_origin_;
  Clock::time_point last_frame_;
  double sim_origin_ = 0.0;
  bool paused_ = false;
  std::string note_;  // why the episode ended, when it failed
  int push_steps_ = 0;
  Ending ending_ = Ending::kNone;
};

std::unique_ptr<SwitchingPolicy> make_controllers(const Options& o, const RobotDescription& robot) {
  try {
    return load_named_policies(o.controllers, robot);
  } catch (const std::invalid_argument& e) {
    throw Error(std::string("--controller: ") + e.what());
  }
}

void run(const Options& o) {
  const RobotDescription robot = load_robot(o.robot);
  WorldSettings settings = world_for(robot);
  apply_engine_options(o.engine_options, settings);
  settings.anchoring.enabled = o.anchoring;
  apply_terrain(o.terrain, settings);
  const std::unique_ptr<SwitchingPolicy> policy = make_controllers(o, robot);
  const std::vector<std::string> backends = backend_names();
  std::size_t backend = static_cast<std::size_t>(
      std::find(backends.begin(), backends.end(), o.backend) - backends.begin());

  Window window(o.width, o.height);
  Session session;
  session.speed = o.speed;
  EpisodeSettings length;
  length.seconds = kMaxEpisodeSeconds;
  while (true) {
    Episode episode(robot, make_backend(backends[backend]));
    LiveView view(o, robot, episode.simulation(), *policy, window, session, backends[backend]);
    const EpisodeOutcome outcome = episode.run(policy.get(), settings, length, 0, {&view});
    if (outcome.failed) {
      // A world that could not be built has no State to show: that is the end of play.
      if (episode.simulation().state().bodies.size() != robot.bodies.size())
        throw Error(outcome.error);
      std::cout << "the episode ended: " << outcome.error << std::endl;
      view.hold(episode.simulation().state(), "ended (r restarts)");
    }
    if (view.ending() == Ending::kQuit) break;
    if (view.ending() == Ending::kNextBackend) {
      backend = (backend + 1) % backends.size();
      std::cout << "backend: " << backends[backend] << std::endl;
    }
  }
  release_drawing_caches();
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  using namespace gaitlab;
  Options o;
  CLI::App app{
      "Play a robot live in a window at real time, on any backend, handing control between "
      "controllers at a key press. Keys: 1..9 hand control to the controllers in the order "
      "given (a line on stdout says which), space pause, r reset, arrow keys push the robot, "
      "b the next backend (restarting the episode), + / - simulation speed, s screenshot, "
      "Esc quits.",
      "play"};
  app.add_option("--robot", o.robot, "Robot file (TOML)")->required()->check(CLI::ExistingFile);
  add_backend_option(app, o.backend, false);
  app.add_option("--controller", o.controllers,
                 "Controller file, or NAME=FILE; repeat it for each controller (key 1 is the "
                 "first, in control at the start)")
      ->required();
  add_anchoring_option(app, o.anchoring);
  add_engine_options(app, o.engine_options);
  add_terrain_options(app, o.terrain);
  app.add_option("--speed", o.speed, "Simulated seconds per second of wall time at the start")
      ->check(number_in(kMinSpeed, kMaxSpeed));
  app.add_option("--width", o.width, "Window width in pixels")->check(CLI::Range(160, 7680));
  app.add_option("--height", o.height, "Window height in pixels")->check(CLI::Range(120, 4320));
  app.add_option("--screenshots", o.screenshots,
                 "Folder the s key writes play-N.png into (default: the current folder)")
      ->check(writable_folder());
  return run_program(app, argc, argv, [&] { run(o); });
}
