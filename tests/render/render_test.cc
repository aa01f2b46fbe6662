// The render program and its library: frame counts and sizes of the videos it writes (read back
// with ffprobe), robot and ground pixels where the camera transform puts them, one panel per
// backend, trajectory files round-tripped from simulate, and its one-line errors that leave no
// file behind.
#include <cairo.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "apps/viz/frame.h"
#include "apps/viz/movie.h"
#include "apps/viz/trajectory.h"
#include "control/controller_file.h"
#include "physics/geometry.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::ProgramResult;
using testing::run_program;

const std::string kRender = GAITLAB_RENDER;
const std::string kSimulate = GAITLAB_SIMULATE;
const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";
const std::string kBox = std::string(GAITLAB_SOURCE_DIR) + "/tests/data/box.toml";

// A program on PATH, as a full path (run_program does not search PATH).
std::string on_path(const std::string& name) {
  std::stringstream dirs(std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path p = fs::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "/usr/bin/" + name;
}

struct VideoInfo {
  int width = 0, height = 0, frames = 0;
};

// ffprobe's count of decoded frames and the picture size.
VideoInfo probe(const fs::path& file) {
  const ProgramResult r = run_program(
      {on_path("ffprobe"), "-v", "error", "-count_frames", "-select_streams", "v:0",
       "-show_entries", "stream=nb_read_frames,width,height", "-of", "csv=p=0", file.string()});
  VideoInfo info;
  char sep = 0;
  std::istringstream in(r.out);
  in >> info.width >> sep >> info.height >> sep >> info.frames;
  return info;
}

// One decoded frame of a video as PNG.
void extract_frame(const fs::path& video, int index, const fs::path& png) {
  const ProgramResult r =
      run_program({on_path("ffmpeg"), "-v", "error", "-y", "-i", video.string(), "-vf",
                   "select=eq(n\\," + std::to_string(index) + ")", "-frames:v", "1", png.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

// A picture read back, with its pixels as colours in [0, 1].
class Image {
 public:
  explicit Image(const fs::path& png)
      : surface_(cairo_image_surface_create_from_png(png.c_str())) {}
  explicit Image(cairo_surface_t* surface) : surface_(cairo_surface_reference(surface)) {}
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;
  ~Image() { cairo_surface_destroy(surface_); }

  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  Rgb at(int x, int y) const {
    cairo_surface_flush(surface_);
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    std::uint32_t px;
    std::memcpy(&px, data + static_cast<std::size_t>(y) * stride + 4 * x, 4);
    return {((px >> 16) & 0xff) / 255.0, ((px >> 8) & 0xff) / 255.0, (px & 0xff) / 255.0};
  }
  Rgb at(Vec2 p) const {
    return at(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
  }
  // Pixels within `tolerance` of `colour` in the rectangle [x0, x1) x [0, height).
  int count(Rgb colour, int x0, int x1, double tolerance) const;

 private:
  cairo_surface_t* surface_;
};

bool near(Rgb a, Rgb b, double tolerance) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
         std::abs(a.b - b.b) <= tolerance;
}

bool robot_coloured(Rgb c, double tolerance) {
  return near(c, kBodyColour, tolerance) || near(c, kFarBodyColour, tolerance);
}

int Image::count(Rgb colour, int x0, int x1, double tolerance) const {
  int n = 0;
  for (int y = 0; y < height(); ++y) {
    for (int x = x0; x < x1; ++x) n += near(at(x, y), colour, tolerance);
  }
  return n;
}

std::string text(Rgb c) {
  // Appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on literal + temporary here.
  std::string out = "(";
  out += std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) + ")";
  return out;
}

int lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

// Each test works in its own empty folder, removed afterwards.
class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gaitlab_render_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path file(const std::string& name) const { return dir_ / name; }
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  // A failed run: non-zero exit, one line on stderr that contains `expected`, and the folder
  // left holding exactly `inputs`.
  void expect_clean_failure(const std::vector<std::string>& args, const std::string& expected,
                            std::vector<std::string> inputs = {}) {
    std::vector<std::string> argv = {kRender};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProgramResult r = run_program(argv);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("render: ", 0), 0u) << r.err;
    std::sort(inputs.begin(), inputs.end());
    EXPECT_EQ(files(), inputs);
  }
  ProgramResult render(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {kRender};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_program(argv);
  }
  // simulate --trajectory into `name`.
  void record(const std::string& robot, const std::string& name, const std::string& seconds) {
    const ProgramResult r =
        run_program({kSimulate, "--robot", robot, "--backend", "box2d", "--seconds", seconds,
                     "--trajectory", file(name).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }

  fs::path dir_;
};

// The camera render uses for the first frame of a scene's initial pose.
Camera initial_camera(const RobotDescription& robot, int width, int height) {
  State s;
  for (const BodyDesc& b : robot.bodies) s.bodies.push_back({b.position.x, b.position.y, b.angle});
  return fit_camera(robot, s, 0.0, width, height);
}

State initial_state(const RobotDescription& robot) {
  State s;
  for (const BodyDesc& b : robot.bodies) s.bodies.push_back({b.position.x, b.position.y, b.angle});
  return s;
}

// Cairo's and fontconfig's font caches freed at the end, so that the leak checker sees none.
class ReleaseDrawingCaches : public ::testing::Environment {
 public:
  void TearDown() override { release_drawing_caches(); }
};
[[maybe_unused]] ::testing::Environment* const kReleaseDrawingCaches =
    ::testing::AddGlobalTestEnvironment(new ReleaseDrawingCaches);

// ---------------------------------------------------------------------------- frame drawing

TEST(DrawFrame, BoxIsBodyColouredGroundIsGroundColoured) {
  const RobotDescription box = load_robot(kBox);
  const State state = initial_state(box);
  const Camera cam = fit_camera(box, state, 0.0, 320, 180);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 320, 180);
  cairo_t* cr = cairo_create(surface);
  draw_frame(cr, cam, box, state, flat_ground(0.0), {"box2d", 0.0, 0.0, ""});
  cairo_destroy(cr);
  const Image image(surface);
  cairo_surface_destroy(surface);

  // The box spans x in [-0.1, 0.1], y in [0, 0.2]: its middle and points just inside its corners.
  for (Vec2 w : {Vec2{0.0, 0.1}, Vec2{-0.08, 0.02}, Vec2{0.08, 0.18}}) {
    EXPECT_TRUE(near(image.at(cam.to_pixel(w)), kBodyColour, 0.01))
        << w.x << "," << w.y << ": " << text(image.at(cam.to_pixel(w)));
  }
  // Below the ground (clear of the distance marks), beside and above the box.
  for (Vec2 w : {Vec2{0.3, -0.1}, Vec2{-0.3, -0.15}}) {
    EXPECT_TRUE(near(image.at(cam.to_pixel(w)), kGroundColour, 0.01))
        << w.x << "," << w.y << ": " << text(image.at(cam.to_pixel(w)));
  }
  for (Vec2 w : {Vec2{0.3, 0.1}, Vec2{0.0, 0.4}}) {
    EXPECT_TRUE(near(image.at(cam.to_pixel(w)), kSkyColour, 0.01))
        << w.x << "," << w.y << ": " << text(image.at(cam.to_pixel(w)));
  }
  // The ground line is at 80% of the height, the box in the middle horizontally.
  EXPECT_NEAR(cam.to_pixel({0.0, 0.0}).y, 0.8 * 180, 1e-9);
  EXPECT_NEAR(cam.to_pixel({0.0, 0.0}).x, 160.0, 1e-9);
}

TEST(DrawFrame, StandingHumanoidHasEveryBodyWhereTheCameraPutsIt) {
  const RobotDescription humanoid = load_robot(kHumanoid);
  const State state = initial_state(humanoid);
  const Camera cam = fit_camera(humanoid, state, 0.0, 640, 360);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 640, 360);
  cairo_t* cr = cairo_create(surface);
  draw_frame(cr, cam, humanoid, state, flat_ground(0.0), {"ode", 0.0, 0.0, ""});
  cairo_destroy(cr);
  const Image image(surface);
  cairo_surface_destroy(surface);
  for (std::size_t i = 0; i < humanoid.bodies.size(); ++i) {
    const Vec2 p = cam.to_pixel(center_of_mass(humanoid.bodies[i], state.bodies[i]));
    EXPECT_TRUE(robot_coloured(image.at(p), 0.01)) << humanoid.bodies[i].name << " at pixel " << p.x
                                                   << "," << p.y << ": " << text(image.at(p));
  }
  // Half a metre in front of the standing robot: sky above the ground, ground below it.
  EXPECT_TRUE(near(image.at(cam.to_pixel({0.6, 1.0})), kSkyColour, 0.01));
  EXPECT_TRUE(near(image.at(cam.to_pixel({0.6, -0.2})), kGroundColour, 0.01));
  // The whole robot is in the picture, with room above its head.
  EXPECT_GT(cam.to_pixel({0.0, 1.75}).y, 20.0);
}

TEST(DrawFrame, TerrainIsDrawnAsTheGroundsProfile) {
  const RobotDescription box = load_robot(kBox);
  const State state = initial_state(box);
  const Camera cam = fit_camera(box, state, 0.0, 640, 180);
  const Terrain bump(0.2, 0.3, {0.0, 0.3, 0.0});  // a 0.3 m peak at x = 0.5
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 640, 180);
  cairo_t* cr = cairo_create(surface);
  draw_frame(cr, cam, box, state, [&](double x) { return bump.height_at(x); },
             {"box2d", 0.0, 0.0, ""});
  cairo_destroy(cr);
  const Image image(surface);
  cairo_surface_destroy(surface);
  EXPECT_TRUE(near(image.at(cam.to_pixel({0.35, 0.08})), kGroundColour, 0.01));  // in the bump
  EXPECT_TRUE(near(image.at(cam.to_pixel({0.5, 0.38})), kSkyColour, 0.01));      // above its peak
  EXPECT_TRUE(near(image.at(cam.to_pixel({1.0, 0.1})), kSkyColour, 0.01));       // flat beyond it
}

// Found by fuzz_trajectory: the robot path of a trajectory is the file's text, echoed escaped
// and cut (300 bytes of 0x82, each shown as 4 characters, cut at 240 shown characters).
TEST(TrajectoryErrors, ARobotPathOfRawBytesIsEscapedAndCut) {
  std::istringstream in("# gaitlab trajectory 1 robot=tests/" + std::string(300, '\x82') +
                        " hash=0x1 backend=box2d\n");
  std::string shown = "tests/";  // 6 + 58 x 4 = 238 characters: the next escape would pass 240
  for (int i = 0; i < 58; ++i) shown += "\\x82";
  try {
    read_trajectory(in, "t.csv");
    FAIL() << "no error";
  } catch (const TrajectoryError& e) {
    EXPECT_STREQ(e.what(), ("t.csv: robot file '" + shown +
                            "...' (306 characters) (recorded in the trajectory) does not exist")
                               .c_str());
  }
}

TEST(Camera, FollowsTheCentreOfMass) {
  const RobotDescription box = load_robot(kBox);
  State state = initial_state(box);
  const Camera base = fit_camera(box, state, 0.0, 320, 180);
  state.bodies[0].x = 3.0;
  const Camera moved = follow(base, box, state);
  EXPECT_NEAR(moved.to_pixel({3.0, 0.1}).x, 160.0, 1e-9);
  EXPECT_EQ(moved.center_y, base.center_y);  // still on the ground: no vertical motion
  state.bodies[0].y = 5.0;                   // thrown high: the camera goes up with it
  const Vec2 high = follow(base, box, state).to_pixel({3.0, 5.0});
  EXPECT_GE(high.y, 180.0 / 3.0 - 1e-9);
}

// ---------------------------------------------------------------------------- videos

TEST_F(RenderTest, GifHasOneFrameEveryFiftiethOfASecond) {
  const fs::path out = file("box.gif");
  const ProgramResult r = render({"--robot", kBox, "--backend", "box2d", "--seconds", "0.5",
                                  "--width", "320", "--height", "180", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const VideoInfo v = probe(out);
  EXPECT_EQ(v.width, 320);
  EXPECT_EQ(v.height, 180);
  EXPECT_EQ(v.frames, 26);  // t = 0 and every 1/50 s to 0.5 s: a GIF's fastest honoured rate
  EXPECT_EQ(files(), std::vector<std::string>{"box.gif"});
}

TEST_F(RenderTest, Mp4HasOneFramePerControlStepOrPerFpsFrame) {
  const ProgramResult r =
      render({"--robot", kBox, "--backend", "box2d", "--seconds", "0.5", "--width", "320",
              "--height", "180", "--out", file("60.mp4").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const VideoInfo v = probe(file("60.mp4"));
  EXPECT_EQ(v.width, 320);
  EXPECT_EQ(v.height, 180);
  EXPECT_EQ(v.frames, 31);  // the initial state and 30 control steps of 1/60 s

  const ProgramResult r30 =
      render({"--robot", kBox, "--backend", "box2d", "--seconds", "0.5", "--width", "320",
              "--height", "180", "--fps", "30", "--out", file("30.mp4").string()});
  ASSERT_EQ(r30.exit_code, 0) << r30.err;
  EXPECT_EQ(probe(file("30.mp4")).frames, 16);
  EXPECT_EQ(files(), (std::vector<std::string>{"30.mp4", "60.mp4"}));
}

TEST_F(RenderTest, SideBySideVideoHasOnePanelPerBackendEachWithTheRobot) {
  const fs::path out = file("all.gif");
  const int panel = 320, height = 180;
  const ProgramResult r =
      render({"--robot", kBox, "--backend", "all", "--seconds", "0.3", "--width",
              std::to_string(panel), "--height", std::to_string(height), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int backends = static_cast<int>(backend_names().size());
  const VideoInfo v = probe(out);
  EXPECT_EQ(v.width, panel * backends);
  EXPECT_EQ(v.height, height);
  EXPECT_EQ(v.frames, 16);

  extract_frame(out, 15, file("last.png"));
  const Image frame(file("last.png"));
  ASSERT_TRUE(frame.ok());
  ASSERT_EQ(frame.width(), panel * backends);
  const RobotDescription box = load_robot(kBox);
  const Camera cam = initial_camera(box, panel, height);
  for (int k = 0; k < backends; ++k) {
    // The box rests where it started, so the camera puts its middle at the panel's middle.
    Vec2 p = cam.to_pixel({0.0, 0.1});
    p.x += k * panel;
    EXPECT_TRUE(near(frame.at(p), kBodyColour, 0.06))
        << backend_names()[k] << ": " << text(frame.at(p));
    // A 0.2 m box at this scale covers about (0.2 scale)^2 pixels.
    const double side = 0.2 * cam.scale;
    EXPECT_GT(frame.count(kBodyColour, k * panel, (k + 1) * panel, 0.06), 0.6 * side * side)
        << backend_names()[k];
  }
}

TEST_F(RenderTest, FilmstripHasFramesSideBySideAndOneRowPerBackend) {
  const ProgramResult r =
      render({"--robot", kHumanoid, "--backend", "all", "--seconds", "1", "--width", "200",
              "--height", "150", "--frames", "4", "--out", file("strip.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image strip(file("strip.png"));
  ASSERT_TRUE(strip.ok());
  const int backends = static_cast<int>(backend_names().size());
  EXPECT_EQ(strip.width(), 4 * 200);
  EXPECT_EQ(strip.height(), backends * 150);

  // The first column is the standing pose at t = 0: the chest where the camera puts it.
  const RobotDescription humanoid = load_robot(kHumanoid);
  const Camera cam = initial_camera(humanoid, 200, 150);
  const int chest = humanoid.find_body("upper_torso");
  ASSERT_GE(chest, 0);
  const State state = initial_state(humanoid);
  for (int row = 0; row < backends; ++row) {
    Vec2 p = cam.to_pixel(center_of_mass(humanoid.bodies[chest], state.bodies[chest]));
    p.y += row * 150;
    EXPECT_TRUE(robot_coloured(strip.at(p), 0.01)) << backend_names()[row];
    EXPECT_TRUE(
        near(strip.at(cam.to_pixel({0.5, -0.15}) + Vec2{0.0, row * 150.0}), kGroundColour, 0.01));
  }
}

TEST_F(RenderTest, ControlledRobotRenders) {
  const RobotDescription humanoid = load_robot(kHumanoid);
  Controller controller(humanoid, ControllerSpec{});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 0.5);
  std::vector<double> weights(controller.parameter_count());
  for (double& w : weights) w = gauss(rng);
  controller.set_parameters(weights);
  save_controller(file("c.toml"), make_controller_file(controller, humanoid));
  const ProgramResult r = render({"--robot", kHumanoid, "--controller", file("c.toml").string(),
                                  "--backend", "bullet", "--seconds", "0.25", "--width", "160",
                                  "--height", "120", "--out", file("c.mp4").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(probe(file("c.mp4")).frames, 16);
}

TEST_F(RenderTest, AnchoringOnEveryBackendGivesEveryBackendAPanel) {
  // A backend without foot anchoring cannot run this world; its panel says so instead.
  const ProgramResult r =
      render({"--robot", kBox, "--backend", "all", "--seconds", "0.1", "--anchoring", "on",
              "--width", "160", "--height", "90", "--out", file("a.mp4").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const VideoInfo v = probe(file("a.mp4"));
  EXPECT_EQ(v.width, 160 * static_cast<int>(backend_names().size()));
  EXPECT_EQ(v.frames, 7);
}

// ---------------------------------------------------------------------------- trajectories

TEST_F(RenderTest, TrajectoryFromSimulateRendersFrameForFrame) {
  record(kHumanoid, "walk.csv", "0.5");
  const Trajectory t = read_trajectory(file("walk.csv"));
  EXPECT_EQ(t.info.backend, "box2d");
  EXPECT_EQ(t.info.robot, fs::path(kHumanoid).lexically_normal());
  EXPECT_EQ(t.info.robot_hash, load_robot(kHumanoid).hash);
  EXPECT_NEAR(t.info.control_dt, 1.0 / 60.0, 1e-6);
  EXPECT_FALSE(t.info.anchoring);
  ASSERT_EQ(t.states.size(), 31u);
  EXPECT_EQ(t.states[0].time, 0.0);
  EXPECT_NEAR(t.states[30].time, 0.5, 1e-9);
  EXPECT_EQ(t.states[30].bodies.size(), 14u);
  EXPECT_FALSE(t.states[30].contacts.empty());  // the feet are on the ground

  const ProgramResult r = render({"--trajectory", file("walk.csv").string(), "--width", "320",
                                  "--height", "180", "--out", file("walk.mp4").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(probe(file("walk.mp4")).frames, 31);
}

TEST_F(RenderTest, SeveralTrajectoriesAreDrawnSideBySide) {
  record(kBox, "a.csv", "0.2");
  record(kHumanoid, "b.csv", "0.3");
  const ProgramResult r =
      render({"--trajectory", file("a.csv").string(), file("b.csv").string(), "--width", "160",
              "--height", "120", "--out", file("ab.mp4").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const VideoInfo v = probe(file("ab.mp4"));
  EXPECT_EQ(v.width, 2 * 160);
  EXPECT_EQ(v.frames, 19);  // as long as the longer one; the shorter holds its last frame
}

// The header of a trajectory of the box scene on `backend`.
TrajectoryInfo box_info(const RobotDescription& box, std::string backend) {
  TrajectoryInfo info;
  info.robot = kBox;
  info.robot_hash = box.hash;
  info.backend = std::move(backend);
  return info;
}

TEST_F(RenderTest, TrajectoryRowsReadBackBitForBit) {
  const RobotDescription box = load_robot(kBox);
  State s;
  s.time = 1.0 / 3.0;
  s.bodies = {{0.1 + 1e-17, -2.5e-5, 3.0, -0.7, 1.0 / 7.0, 9.0}};
  s.contacts = {{0, {-0.1, 1e-12}, 4.905}, {0, {0.1, 0.0}, 4.9050000001}};
  s.anchors = {{-0.1, 0.0}, {0.25, -1e-3}};
  s.anchor_forces = {-12.5 + 1e-13, 0.0};
  TrajectoryInfo info = box_info(box, "ode");
  info.control_dt = 0.01;
  info.anchoring = true;
  {
    std::ofstream out(file("t.csv"));
    write_trajectory_header(out, info, box);
    State first = s;
    first.time = 0.0;
    first.contacts.clear();
    first.anchors.clear();
    write_trajectory_row(out, box, first);
    write_trajectory_row(out, box, s);
  }
  const Trajectory t = read_trajectory(file("t.csv"));
  EXPECT_EQ(t.info.backend, "ode");
  EXPECT_TRUE(t.info.anchoring);
  EXPECT_EQ(t.info.control_dt, 0.01);
  ASSERT_EQ(t.states.size(), 2u);
  EXPECT_TRUE(t.states[0].contacts.empty());
  EXPECT_TRUE(t.states[0].anchors.empty());
  const State& r = t.states[1];
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.bodies[0].x, s.bodies[0].x);
  EXPECT_EQ(r.bodies[0].vy, s.bodies[0].vy);
  ASSERT_EQ(r.contacts.size(), 2u);
  EXPECT_EQ(r.contacts[1].point, s.contacts[1].point);
  EXPECT_EQ(r.contacts[1].normal_force, s.contacts[1].normal_force);
  ASSERT_EQ(r.anchors.size(), 2u);
  EXPECT_EQ(r.anchors[1], s.anchors[1]);
  EXPECT_EQ(r.anchor_forces, s.anchor_forces);
}

// A trajectory written before anchors had a force (x:y) reads with force 0.
TEST_F(RenderTest, OldTrajectoryAnchorsReadWithForceZero) {
  const RobotDescription box = load_robot(kBox);
  const TrajectoryInfo info = box_info(box, "ode");
  State s = initial_state(box);
  s.anchors = {{-0.1, 0.0}};
  s.anchor_forces = {3.0};
  {
    std::ofstream out(file("t.csv"));
    write_trajectory_header(out, info, box);
    write_trajectory_row(out, box, s);
  }
  std::stringstream whole;
  whole << std::ifstream(file("t.csv")).rdbuf();
  std::string csv = whole.str();
  const std::size_t at = csv.rfind(":3\n");
  ASSERT_NE(at, std::string::npos) << csv;
  csv.erase(at, 2);  // ":3" off the anchor
  std::ofstream(file("old.csv")) << csv;
  const Trajectory t = read_trajectory(file("old.csv"));
  ASSERT_EQ(t.states.size(), 1u);
  ASSERT_EQ(t.states[0].anchors.size(), 1u);
  EXPECT_EQ(t.states[0].anchor_forces, std::vector<double>{0.0});
}

TEST_F(RenderTest, TerrainParametersSurviveTheHeader) {
  const RobotDescription box = load_robot(kBox);
  TrajectoryInfo info = box_info(box, "box2d");
  info.terrain.seed = 12345678901234567ull;
  info.terrain.amplitude = 0.05;
  info.terrain.roughness = 0.55;
  {
    std::ofstream out(file("t.csv"));
    write_trajectory_header(out, info, box);
    write_trajectory_row(out, box, initial_state(box));
  }
  const Trajectory t = read_trajectory(file("t.csv"));
  EXPECT_EQ(t.info.terrain.seed, info.terrain.seed);
  EXPECT_EQ(t.info.terrain.amplitude, 0.05);
  EXPECT_EQ(t.info.terrain.roughness, 0.55);
  EXPECT_EQ(t.info.terrain.length, TerrainParams{}.length);
  const Track track = track_from_trajectory(t);
  const Terrain expected = generate_terrain(info.terrain);
  ASSERT_FALSE(track.terrain.flat());
  for (double x : {0.7, 3.3, 20.0}) EXPECT_EQ(track.terrain.height_at(x), expected.height_at(x));

  // Flat ground writes no terrain keys at all.
  info.terrain = {};
  std::ostringstream flat;
  write_trajectory_header(flat, info, box);
  EXPECT_EQ(flat.str().find("terrain"), std::string::npos) << flat.str();
}

TEST_F(RenderTest, RobotPathWithSpacesSurvivesTheHeader) {
  fs::create_directories(file("my robots"));
  fs::copy_file(kBox, file("my robots") / "box 1.toml");
  record((file("my robots") / "box 1.toml").string(), "t.csv", "0.1");
  const Trajectory t = read_trajectory(file("t.csv"));
  EXPECT_EQ(t.info.robot, file("my robots") / "box 1.toml");
  EXPECT_EQ(t.states.size(), 7u);
}

// ---------------------------------------------------------------------------- errors

TEST_F(RenderTest, UnknownOutputExtensionIsOneLineAndNoFile) {
  expect_clean_failure({"--robot", kBox, "--backend", "box2d", "--seconds", "0.1", "--out",
                        file("box.avi").string()},
                       "unknown output extension '.avi'");
}

TEST_F(RenderTest, MissingTrajectoryFileIsOneLineAndNoFile) {
  expect_clean_failure({"--trajectory", file("nope.csv").string(), "--out", file("x.gif").string()},
                       "nope.csv");
}

TEST_F(RenderTest, TrajectoryTogetherWithRobotIsOneLineAndNoFile) {
  record(kBox, "t.csv", "0.1");
  expect_clean_failure(
      {"--trajectory", file("t.csv").string(), "--robot", kBox, "--out", file("x.gif").string()},
      "excludes", {"t.csv"});
}

TEST_F(RenderTest, NeitherTrajectoryNorRobotIsAUsageError) {
  expect_clean_failure({"--out", file("x.gif").string()}, "--trajectory");
}

TEST_F(RenderTest, TrajectoryOfAnotherVersionIsOneLine) {
  record(kBox, "t.csv", "0.1");
  std::ifstream in(file("t.csv"));
  std::string all((std::istreambuf_iterator<char>(in)), {});
  all.replace(all.find("trajectory 1"), 12, "trajectory 2");
  std::ofstream(file("v2.csv")) << all;
  expect_clean_failure({"--trajectory", file("v2.csv").string(), "--out", file("x.mp4").string()},
                       "trajectory format version 2, but this program reads version 1",
                       {"t.csv", "v2.csv"});
}

TEST_F(RenderTest, FileThatIsNoTrajectoryIsOneLine) {
  std::ofstream(file("t.csv")) << "t,box.x\n0,0\n";
  expect_clean_failure({"--trajectory", file("t.csv").string(), "--out", file("x.mp4").string()},
                       "not a gaitlab trajectory", {"t.csv"});
}

TEST_F(RenderTest, TrajectoryWhoseRobotFileIsGoneIsOneLine) {
  fs::copy_file(kBox, file("box.toml"));
  record(file("box.toml").string(), "t.csv", "0.1");
  fs::remove(file("box.toml"));
  expect_clean_failure({"--trajectory", file("t.csv").string(), "--out", file("x.gif").string()},
                       "box.toml' (recorded in the trajectory) does not exist", {"t.csv"});
}

TEST_F(RenderTest, TrajectoryWhoseRobotChangedIsOneLine) {
  fs::copy_file(kBox, file("box.toml"));
  record(file("box.toml").string(), "t.csv", "0.1");
  std::ifstream in(file("box.toml"));
  std::string robot((std::istreambuf_iterator<char>(in)), {});
  in.close();
  robot.replace(robot.find("mass = 1.0"), 10, "mass = 2.0");
  std::ofstream(file("box.toml")) << robot;
  expect_clean_failure({"--trajectory", file("t.csv").string(), "--out", file("x.gif").string()},
                       "has changed since the trajectory was recorded", {"box.toml", "t.csv"});
}

TEST_F(RenderTest, OddSizedMp4IsOneLineAndNoFile) {
  expect_clean_failure({"--robot", kBox, "--backend", "box2d", "--seconds", "0.1", "--width", "321",
                        "--out", file("x.mp4").string()},
                       "even width and height");
}

TEST_F(RenderTest, FpsAboveTheControlRateIsOneLineAndNoFile) {
  expect_clean_failure({"--robot", kBox, "--backend", "box2d", "--seconds", "0.1", "--fps", "120",
                        "--out", file("x.mp4").string()},
                       "above the simulation's 60 frames per second");
  expect_clean_failure({"--robot", kBox, "--backend", "box2d", "--seconds", "0.1", "--fps", "60",
                        "--out", file("x.gif").string()},
                       "a GIF shows at most 50 frames per second");
}

TEST_F(RenderTest, OutputInAMissingFolderIsOneLine) {
  expect_clean_failure({"--robot", kBox, "--backend", "box2d", "--seconds", "0.1", "--out",
                        file("no/such/x.gif").string()},
                       "does not exist");
}

// Ctrl-C while the movie is being encoded: render stops between frames, removes its temporary
// files (the movie, ffmpeg's output, beside --out) and says so; the folder is as it was.
TEST_F(RenderTest, InterruptedLeavesNoTemporaryFile) {
  const fs::path err =
      fs::temp_directory_path() / ("gaitlab_render_err_" + std::to_string(::getpid()));
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDERR_FILENO);
    const std::string out = file("x.mp4").string();
    ::execl(kRender.c_str(), kRender.c_str(), "--robot", kHumanoid.c_str(), "--backend", "box2d",
            "--seconds", "30", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  // Until a temporary file is there: the frames are being written.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool encoding = false;
  while (!encoding && std::chrono::steady_clock::now() < deadline) {
    for (const std::string& name : files()) encoding |= name.find(".tmp.") != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(encoding);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream in(err);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}),
            "render: interrupted; no output written\n");
  EXPECT_EQ(files(), std::vector<std::string>{});
  fs::remove(err);
}

TEST_F(RenderTest, AnOutThatIsAFolderIsOneLineBeforeAnyWork) {
  fs::create_directories(file("x.gif"));
  expect_clean_failure(
      {"--robot", kBox, "--backend", "box2d", "--seconds", "0.1", "--out", file("x.gif").string()},
      "render: --out: " + file("x.gif").string() + ": is a folder, not a file (see --help)",
      {"x.gif"});
}

TEST_F(RenderTest, HelpExplainsEveryOption) {
  const ProgramResult r = render({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--trajectory", "--robot", "--controller", "--backend", "--seconds",
                           "--out", "--fps", "--width", "--height", "--anchoring", "--frames"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace gaitlab
