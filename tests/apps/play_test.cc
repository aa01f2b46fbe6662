// The play program in a real X server (Xvfb), driven by real key presses (xdotool): it opens a
// window, hands control over at a key (one line on stdout, and the heads-up says so), writes a
// screenshot that shows the robot, and Esc ends it with exit 0. Without a display it says so in
// one line.
#include <cairo.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <thread>

#include "tests/support/files.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::ProgramResult;
using testing::read;
using testing::run_program;
using testing::StartedProgram;

const std::string kPlay = GAITLAB_PLAY;
const std::string kSource = GAITLAB_SOURCE_DIR;
const std::string kWalkers = kSource + "/robots/controllers/humanoid/";

bool eventually(const std::function<bool()>& done, double seconds = 30.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// SDL 2.26 opens libdbus itself (dlopen) at SDL_Init and closes it at SDL_Quit with its
// allocations alive, in a module gone by exit that no suppression can name: the sanitizer build
// checks play for memory errors here, not leaks (as mpi_evolve_test does for Open MPI).
void without_leak_checks() {
  const char* asan = std::getenv("ASAN_OPTIONS");
  ::setenv("ASAN_OPTIONS", (std::string(asan ? asan : "") + ":detect_leaks=0").c_str(), 1);
}

class Play : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* tool : {"/usr/bin/Xvfb", "/usr/bin/xdotool"}) {
      ASSERT_TRUE(fs::exists(tool)) << tool << " is missing: scripts/setup installs it";
    }
    without_leak_checks();
    dir_ = fs::temp_directory_path() / ("gaitlab_play_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "x");
    // Xvfb picks a free display itself and writes its number (to stdout here) once it listens:
    // a number of our own choosing once met the socket a killed server had left behind, which
    // "existed" before this server listened, and play found no display.
    xvfb_ = std::make_unique<StartedProgram>(
        std::vector<std::string>{"/usr/bin/Xvfb", "-displayfd", "1", "-screen", "0", "1024x768x24",
                                 "-nolisten", "tcp"},
        dir_ / "x");
    ASSERT_TRUE(eventually([&] { return read(dir_ / "x" / "stdout").ends_with('\n'); }))
        << read(dir_ / "x" / "stderr");
    std::string display = trimmed(read(dir_ / "x" / "stdout"));
    display.insert(display.begin(), ':');  // (not ":" + ...: GCC 12 warns, -Wrestrict, wrongly)
    ::setenv("DISPLAY", display.c_str(), 1);
    // The server a client reaches at that name is this one: its screen's size.
    ProgramResult geometry;
    ASSERT_TRUE(eventually([&] {
      geometry = run_program({"/usr/bin/xdotool", "getdisplaygeometry"});
      return geometry.out == "1024 768\n";
    })) << display
        << ": " << geometry.out << geometry.err << read(dir_ / "x" / "stderr");
  }
  void TearDown() override {
    // SIGTERM: the server removes its socket and lock file (SIGKILL leaves them behind).
    if (xvfb_) xvfb_->terminate();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // Starts play with `args` and returns the id of its window, once it is mapped; "" if it never
  // is, with why in `why`. Mapped in about a second here, but once, under ASan in a CI run
  // beside two busy campaigns, not within 30 s: the wait is an upper bound, so it is generous.
  // Twice in CI runs under ASan, play (then its SDL) could not reach a display that answered
  // this test: a play that says so is started again, up to 3 times in all.
  std::string start_play(std::unique_ptr<StartedProgram>& play,
                         const std::vector<std::string>& args, std::string& why) {
    for (int start = 1; start <= 3; ++start) {
      play = std::make_unique<StartedProgram>(args, dir_);
      std::string id;
      eventually(
          [&] {
            if (play->has_ended()) return true;
            const ProgramResult r = run_program(
                {"/usr/bin/xdotool", "search", "--onlyvisible", "--name", "gaitlab play"});
            id = trimmed(r.out.substr(0, r.out.find('\n')));
            return r.exit_code == 0 && !id.empty();
          },
          120.0);
      if (!id.empty()) return id;
      const std::string err = play->has_ended() ? play->finish().err : read(dir_ / "stderr");
      why += "play, start " + std::to_string(start) + ": " + err;
      if (err.find("cannot reach the display") == std::string::npos) break;
    }
    why += "Xvfb: " + read(dir_ / "x" / "stderr");
    return "";
  }
  std::string title(const std::string& id) {
    return trimmed(run_program({"/usr/bin/xdotool", "getwindowname", id}).out);
  }
  // Sends a key that leaves the window open, retried until xdotool succeeds: under load it has
  // failed (exit 1) on a window it had just found, once in a CI run.
  void key(const std::string& id, const std::string& name) {
    ProgramResult r;
    EXPECT_TRUE(eventually(
        [&] {
          r = run_program({"/usr/bin/xdotool", "key", "--window", id, name});
          return r.exit_code == 0;
        },
        10.0))
        << "xdotool key " << name << ": " << r.err;
  }
  std::string out() { return read(dir_ / "stdout"); }

  fs::path dir_;
  std::unique_ptr<StartedProgram> xvfb_;
};

// How many of a PNG's pixels have the robot's body colour (apps/viz/frame.h, kBodyColour).
int body_pixels(const fs::path& png) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return -1;
  }
  const int w = cairo_image_surface_get_width(s);
  const int h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  int n = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t p = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
      const int r = (p >> 16) & 0xff, g = (p >> 8) & 0xff, b = p & 0xff;
      // kBodyColour {0.20, 0.45, 0.80}: (51, 115, 204)
      if (std::abs(r - 51) <= 3 && std::abs(g - 115) <= 3 && std::abs(b - 204) <= 3) ++n;
    }
  }
  cairo_surface_destroy(s);
  return n;
}

TEST_F(Play, AKeyHandsOverAScreenshotShowsTheRobotAndEscQuits) {
  std::unique_ptr<StartedProgram> play;
  std::string why;
  const std::string id =
      start_play(play,
                 {kPlay, "--robot", kSource + "/robots/models/humanoid.toml", "--backend", "box2d",
                  "--controller", "walk=" + kWalkers + "walker-1.controller.toml", "--controller",
                  "other=" + kWalkers + "walker-4.controller.toml", "--screenshots", dir_.string(),
                  "--width", "640", "--height", "360"},
                 why);
  ASSERT_FALSE(id.empty()) << why;
  EXPECT_TRUE(eventually([&] {
    return title(id).starts_with("gaitlab play: walk in control (1/2) on box2d, ");
  })) << title(id);
  key(id, "2");
  ASSERT_TRUE(eventually([&] { return out().find("control: other at ") != std::string::npos; }))
      << out();
  EXPECT_TRUE(eventually([&] {
    return title(id).starts_with("gaitlab play: other in control (2/2) on box2d, ");
  })) << title(id);
  key(id, "s");
  ASSERT_TRUE(eventually([&] { return out().find("screenshot: ") != std::string::npos; })) << out();
  const fs::path png = dir_ / "play-1.png";
  EXPECT_NE(out().find("screenshot: " + png.string() + "\n"), std::string::npos) << out();
  EXPECT_GT(body_pixels(png), 500);  // the robot, drawn: not a blank window
  // Play quits on Esc's press, so xdotool's release can find the window gone (BadWindow, exit
  // 1, seen once in CI): the key has landed when play has ended, not when xdotool says so.
  ASSERT_TRUE(eventually(
      [&] {
        if (!play->has_ended()) run_program({"/usr/bin/xdotool", "key", "--window", id, "Escape"});
        return play->has_ended();
      },
      10.0));
  const ProgramResult r = play->finish();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // One line per hand-over: exactly one here.
  EXPECT_EQ(r.out.find("control: "), r.out.rfind("control: "));
}

// play with DISPLAY set to `display` (unset if null), no Wayland, SDL's driver not chosen.
ProgramResult play_on(const char* display) {
  without_leak_checks();
  if (display != nullptr) {
    ::setenv("DISPLAY", display, 1);
  } else {
    ::unsetenv("DISPLAY");
  }
  ::unsetenv("WAYLAND_DISPLAY");
  ::unsetenv("SDL_VIDEODRIVER");
  return run_program({kPlay, "--robot", kSource + "/robots/models/humanoid.toml", "--backend",
                      "box2d", "--controller", kWalkers + "walker-1.controller.toml"});
}

TEST(PlayWithoutDisplay, IsOneLine) {
  const ProgramResult r = play_on(nullptr);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "play: cannot open a window: no display (DISPLAY is not set): set it, or run "
            "simulate --switch and render instead\n");
  EXPECT_EQ(r.out, "");
}

// A display that does not answer is one line too, not a window drawn nowhere (SDL's offscreen
// driver, its fallback) that play would run forever.
TEST(PlayWithoutDisplay, AnUnreachableDisplayIsOneLine) {
  const ProgramResult r = play_on(":4095");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "play: cannot open a window: cannot reach the display (DISPLAY=:4095: x11 not "
            "available): start it or name one that runs, or run simulate --switch and render "
            "instead\n");
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace gaitlab
