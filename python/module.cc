// The Python module's C++ part, gaitlab._core: thin bindings of python/env.h (the environment
// on the episode loop), its vectorised form on a thread pool, controller files, and the
// readers of trajectories and configs. The Python package (python/gaitlab/) adds the spaces,
// the Gymnasium registration and the readers of CSV and JSON files.
//
// What runs per step runs in C++ with the GIL released: Python hands in an action array (read
// in place when it is a C-contiguous float64 array) and gets back a new observation array that
// the features are written into directly.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/viz/trajectory.h"
#include "control/controller_file.h"
#include "evolution/config.h"
#include "learning/config.h"
#include "physics/registry.h"
#include "python/env.h"
#include "python/frame_rgb.h"
#include "robots/loader.h"
#include "util/error.h"
#include "util/random.h"
#include "util/thread_pool.h"

namespace py = pybind11;

namespace gaitlab {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// --- options -----------------------------------------------------------------------------

template <class T>
T take(py::dict& options, const char* key, T fallback) {
  if (!options.contains(key)) return fallback;
  const py::object value = options[key];
  PyDict_DelItemString(options.ptr(), key);
  if (value.is_none()) return fallback;
  return value.cast<T>();
}

EnvAction parse_action(const std::string& name) {
  if (name == "outputs") return EnvAction::kOutputs;
  if (name == "rest_angles") return EnvAction::kRestAngles;
  throw std::invalid_argument("action: '" + name + "' is not one of outputs, rest_angles");
}

// The keyword options of Env, VectorEnv and Controller.run, every one checked; an unknown one
// is a TypeError, as Python's own functions say.
EnvOptions parse_options(py::dict options, const std::string& who) {
  EnvOptions o;
  o.robot = take<std::string>(options, "robot", "");
  o.backend = take<std::string>(options, "backend", o.backend);
  o.anchoring = take<bool>(options, "anchoring", o.anchoring);
  o.terrain.amplitude = take<double>(options, "terrain_amplitude", o.terrain.amplitude);
  o.terrain.seed = take<std::uint64_t>(options, "terrain_seed", o.terrain.seed);
  o.engine_options = take<std::vector<std::string>>(options, "engine_options", {});
  o.episode.seconds = take<double>(options, "seconds", o.episode.seconds);
  o.episode.state_noise = take<double>(options, "state_noise", 0.0);
  o.episode.feature_noise = take<double>(options, "feature_noise", 0.0);
  o.episode.torque_noise = take<double>(options, "torque_noise", 0.0);
  o.episode.pose_noise = take<double>(options, "pose_noise", 0.0);
  o.episode.stride = take<double>(options, "stride", 0.0);
  o.features = take<std::string>(options, "features", "");
  o.clock_period = take<double>(options, "clock_period", 0.0);
  o.action = parse_action(take<std::string>(options, "action", "outputs"));
  o.stiffness = take<double>(options, "stiffness", o.stiffness);
  o.reward.fall_penalty = take<double>(options, "fall_penalty", o.reward.fall_penalty);
  o.reward.end_on_fall = take<bool>(options, "end_on_fall", o.reward.end_on_fall);
  if (!options.empty()) {
    const std::string key = py::str(options.begin()->first);
    throw py::type_error(who + "() got an unexpected keyword argument '" + key + "'");
  }
  return o;
}

py::dict terms_dict(const StepTerms& t, const StepEnv& env) {
  py::dict info;
  info["time"] = env.state().time;
  info["min_x"] = t.min_x;
  info["com_x"] = t.com_x;
  info["head_low"] = t.head_low;
  info["front_foot"] = t.front_foot;
  info["foot_changed"] = t.foot_changed;
  info["stepped"] = t.stepped;
  info["step_length"] = t.step_length;
  info["airborne"] = t.airborne;
  info["planted"] = t.planted;
  info["com_dx"] = t.com_dx;
  info["energy"] = t.energy;
  if (env.outcome().failed) info["error"] = env.outcome().error;
  return info;
}

std::span<const double> action_span(const DoubleArray& action) {
  if (action.ndim() != 1)
    throw std::invalid_argument("the action must be a one-dimensional array, not " +
                                std::to_string(action.ndim()) + "-dimensional");
  return {action.data(), static_cast<std::size_t>(action.size())};
}

// --- Env -----------------------------------------------------------------------------------

// One environment: StepEnv, the episode seeds, the picture.
class CoreEnv {
 public:
  CoreEnv(const EnvOptions& options, std::uint64_t seed, int width, int height)
      : env_(options), next_seed_(seed), frame_(width, height) {}

  StepEnv& env() { return env_; }

  // Seeds: the given one, else the next of the sequence seed, splitmix64(seed), ...
  py::tuple reset(std::optional<std::uint64_t> seed) {
    check_open();
    if (seed) next_seed_ = *seed;
    const std::uint64_t episode_seed = next_seed_;
    next_seed_ = splitmix64(next_seed_);
    py::array_t<double> obs(env_.observation_size());
    {
      py::gil_scoped_release release;
      env_.reset(episode_seed, {obs.mutable_data(), static_cast<std::size_t>(obs.size())});
    }
    frame_.restart();
    py::dict info = terms_dict(env_.terms(), env_);
    info["seed"] = episode_seed;
    return py::make_tuple(obs, info);
  }

  py::tuple step(const DoubleArray& action) {
    check_open();
    const std::span<const double> a = action_span(action);
    py::array_t<double> obs(env_.observation_size());
    EnvStep r;
    {
      py::gil_scoped_release release;
      r = env_.step(a, {obs.mutable_data(), static_cast<std::size_t>(obs.size())});
    }
    return py::make_tuple(obs, r.reward, r.terminated, r.truncated, terms_dict(env_.terms(), env_));
  }

  py::array_t<std::uint8_t> render() {
    check_open();
    if (!env_.started()) throw std::logic_error("render() before reset()");
    py::array_t<std::uint8_t> rgb({frame_.height(), frame_.width(), 3});
    frame_.draw(env_.robot(), env_.world(), env_.state(), env_.options().backend,
                {rgb.mutable_data(), static_cast<std::size_t>(rgb.size())});
    return rgb;
  }

  void close() { closed_ = true; }
  bool closed() const { return closed_; }

 private:
  void check_open() const {
    if (closed_) throw std::logic_error("the environment is closed");
  }

  StepEnv env_;
  std::uint64_t next_seed_;
  FrameRgb frame_;
  bool closed_ = false;
};

// The binding's overhead, measured in the same process: `steps` steps of the same loop the
// benchmark runs from Python (step with one action, reset at the episode's end), in C++.
double cpp_step_loop(CoreEnv& core, const DoubleArray& action, int steps) {
  const std::span<const double> a = action_span(action);
  StepEnv& env = core.env();
  std::vector<double> obs(static_cast<std::size_t>(env.observation_size()));
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    if (!env.running()) env.reset(0, obs);
    env.step(a, obs);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --- VectorEnv -------------------------------------------------------------------------------

// n environments stepped together on a thread pool, each world by one thread at a time (a
// world is never shared). An environment whose episode ended at one step is reset at the next
// (its action then ignored), with the next seed of its own sequence: Gymnasium's "next step"
// autoreset. Environment i's seeds are those of an Env with seed + i.
class CoreVectorEnv {
 public:
  CoreVectorEnv(int n, int threads, const EnvOptions& options, std::uint64_t seed) {
    // One thread steps the worlds itself: through a pool of one thread, VectorEnv(2) of the
    // humanoid on Box2D made 13800 env steps/s, stepping them itself 17900 (the hand-over and
    // back costs about as much as a 55 us step).
    if (check_count(n, threads) > 1) pool_.emplace(threads);
    for (int i = 0; i < n; ++i) envs_.push_back(std::make_unique<StepEnv>(options));
    seeds_.assign(n, 0);
    ended_.assign(n, false);
    set_seeds(seed);
  }

  int size() const { return static_cast<int>(envs_.size()); }
  const StepEnv& first() const { return *envs_.front(); }

  py::tuple reset(std::optional<std::uint64_t> seed) {
    if (seed) set_seeds(*seed);
    py::array_t<double> obs({size(), first().observation_size()});
    double* out = obs.mutable_data();
    {
      py::gil_scoped_release release;
      for_each_env([&](int i) { reset_one(i, row(out, i)); });
    }
    return py::make_tuple(obs, py::dict());
  }

  py::tuple step(const DoubleArray& actions) {
    const int a = static_cast<int>(check_actions(actions));
    py::array_t<double> obs({size(), first().observation_size()});
    py::array_t<double> rewards(size());
    py::array_t<bool> terminated(size()), truncated(size());
    double* out = obs.mutable_data();
    double* r = rewards.mutable_data();
    bool* term = terminated.mutable_data();
    bool* trunc = truncated.mutable_data();
    const double* in = actions.data();
    {
      py::gil_scoped_release release;
      for_each_env([&](int i) {
        if (ended_[i] || !envs_[i]->running()) {
          reset_one(i, row(out, i));
          r[i] = 0.0;
          term[i] = trunc[i] = false;
        } else {
          const EnvStep s = envs_[i]->step({in + i * a, static_cast<std::size_t>(a)}, row(out, i));
          r[i] = s.reward;
          term[i] = s.terminated;
          trunc[i] = s.truncated;
        }
        ended_[i] = term[i] || trunc[i];
      });
    }
    return py::make_tuple(obs, rewards, terminated, truncated, py::dict());
  }

 private:
  static int check_count(int n, int threads) {
    if (n < 1)
      throw std::invalid_argument("VectorEnv: n must be at least 1, not " + std::to_string(n));
    if (threads < 1 || threads > n)
      throw std::invalid_argument("VectorEnv: threads must be in [1, n = " + std::to_string(n) +
                                  "], not " + std::to_string(threads));
    return threads;
  }
  template <class Job>
  void for_each_env(const Job& job) {
    if (!pool_) {
      for (int i = 0; i < size(); ++i) job(i);
      return;
    }
    pool_->parallel_for(size(), [&job](int, int i) { job(i); });
  }
  void set_seeds(std::uint64_t seed) {
    for (int i = 0; i < size(); ++i) seeds_[i] = seed + static_cast<std::uint64_t>(i);
  }
  std::span<double> row(double* out, int i) const {
    const auto n = static_cast<std::size_t>(first().observation_size());
    return {out + i * n, n};
  }
  void reset_one(int i, std::span<double> obs) {
    envs_[i]->reset(seeds_[i], obs);
    seeds_[i] = splitmix64(seeds_[i]);
    ended_[i] = false;
  }
  // Every action is checked before any world moves, so a bad one leaves them all as they were.
  std::size_t check_actions(const DoubleArray& actions) const {
    const auto a = static_cast<std::size_t>(first().action_size());
    if (actions.ndim() != 2 || actions.shape(0) != size() ||
        static_cast<std::size_t>(actions.shape(1)) != a)
      throw std::invalid_argument("the actions must be an array of shape (" +
                                  std::to_string(size()) + ", " + std::to_string(a) + ")");
    for (int i = 0; i < size(); ++i) envs_[i]->check_action({actions.data() + i * a, a});
    return a;
  }

  std::optional<ThreadPool> pool_;  // none for one thread
  std::vector<std::unique_ptr<StepEnv>> envs_;
  std::vector<std::uint64_t> seeds_;
  std::vector<char> ended_;
};

// --- controllers and files ---------------------------------------------------------------------

// Keeps each State of an episode, the first one the reset's.
class Recorder final : public EpisodeObserver {
 public:
  void begin(const State& initial, const StepTerms&) override { states.assign(1, initial); }
  bool observe(const EpisodeStep& step) override {
    states.push_back(step.state);
    return true;
  }
  std::vector<State> states;
};

py::dict states_dict(const std::vector<State>& states, const RobotDescription& robot) {
  const auto n = static_cast<py::ssize_t>(states.size());
  const auto b = static_cast<py::ssize_t>(robot.bodies.size());
  py::array_t<double> time(n), bodies({n, b, py::ssize_t{6}});
  double* t = time.mutable_data();
  double* out = bodies.mutable_data();
  for (const State& s : states) {
    *t++ = s.time;
    for (const BodyState& body : s.bodies) {
      for (double v : {body.x, body.y, body.angle, body.vx, body.vy, body.omega}) *out++ = v;
    }
  }
  std::vector<std::string> names;
  for (const BodyDesc& body : robot.bodies) names.push_back(body.name);
  py::dict d;
  d["time"] = time;
  d["bodies"] = bodies;
  d["body_names"] = names;
  d["columns"] = std::vector<std::string>{"x", "y", "angle", "vx", "vy", "omega"};
  return d;
}

class CoreController {
 public:
  CoreController(const std::filesystem::path& path, const std::filesystem::path& robot)
      : robot_path_(robot),
        robot_(std::make_unique<RobotDescription>(load_robot(robot))),
        file_(load_controller(path, *robot_)),
        policy_(make_policy(file_, *robot_)) {}

  const ControllerFile& file() const { return file_; }
  const RobotDescription& robot() const { return *robot_; }

  // One episode of the controller in the world the options make (as Env makes it).
  py::dict run(py::kwargs kwargs) {
    py::dict options(kwargs);
    const std::uint64_t seed = take<std::uint64_t>(options, "seed", 0);
    options["robot"] = robot_path_.string();
    EnvOptions o = parse_options(options, "Controller.run");
    const WorldSettings world = env_world(o, *robot_);
    Recorder recorder;
    EpisodeOutcome outcome;
    {
      py::gil_scoped_release release;
      Episode episode(*robot_, make_backend(o.backend));
      outcome = episode.run(policy_.get(), world, o.episode, seed, {&recorder});
    }
    py::dict d = states_dict(recorder.states, *robot_);
    d["backend"] = o.backend;
    d["steps"] = outcome.steps;
    d["failed"] = outcome.failed;
    d["error"] = outcome.error;
    return d;
  }

 private:
  std::filesystem::path robot_path_;
  std::unique_ptr<RobotDescription> robot_;
  ControllerFile file_;
  std::unique_ptr<Policy> policy_;
};

std::string_view kind_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kNetwork:
      return "network";
    case ControllerKind::kQNet:
      return "qnet";
    case ControllerKind::kQTree:
      return "qtree";
  }
  return "network";
}

py::dict trajectory_dict(const std::filesystem::path& path) {
  const Trajectory t = read_trajectory(path);
  py::dict d = states_dict(t.states, t.robot);
  d["robot"] = t.info.robot;
  d["robot_name"] = t.robot.name;
  d["backend"] = t.info.backend;
  d["control_dt"] = t.info.control_dt;
  d["anchoring"] = t.info.anchoring;
  d["ground_height"] = t.info.ground_height;
  d["terrain_amplitude"] = t.info.terrain.amplitude;
  d["terrain_seed"] = t.info.terrain.seed;
  return d;
}

// "evolve" or "learn": which program's config the file is, checked by that program's parser.
std::string check_config(const std::filesystem::path& path) {
  try {
    load_config(path);
    return "evolve";
  } catch (const Error& evolve_error) {
    try {
      load_learn_config(path);
      return "learn";
    } catch (const Error&) {
      throw evolve_error;
    }
  }
}

void register_errors(py::module_& m) {
  // The project's errors are about what was asked for (a bad file, a bad value): ValueError,
  // with the project's message.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("backend_names", &backend_names, "The registered physics engines, in a fixed order.");
}

void bind_env(py::module_& m) {
  py::class_<CoreEnv>(m, "Env")
      .def(py::init([](py::kwargs kwargs) {
        py::dict options(kwargs);
        const std::uint64_t seed = take<std::uint64_t>(options, "seed", 0);
        const int width = take<int>(options, "render_width", 640);
        const int height = take<int>(options, "render_height", 360);
        return std::make_unique<CoreEnv>(parse_options(options, "Env"), seed, width, height);
      }))
      .def("reset", &CoreEnv::reset, py::arg("seed") = py::none())
      .def("step", &CoreEnv::step, py::arg("action"))
      .def("render", &CoreEnv::render)
      .def("close", &CoreEnv::close)
      .def_property_readonly("closed", &CoreEnv::closed)
      .def_property_readonly("observation_size",
                             [](CoreEnv& e) { return e.env().observation_size(); })
      .def_property_readonly("action_size", [](CoreEnv& e) { return e.env().action_size(); })
      .def_property_readonly("feature_names", [](CoreEnv& e) { return e.env().feature_names(); })
      .def_property_readonly("robot_name", [](CoreEnv& e) { return e.env().robot().name; })
      .def_property_readonly("control_dt", [](CoreEnv& e) { return e.env().world().control_dt; })
      .def_property_readonly("steps", [](CoreEnv& e) { return e.env().steps(); })
      .def_property_readonly("episode_reward", [](CoreEnv& e) { return e.env().episode_reward(); })
      .def("body_states",
           [](CoreEnv& e) { return states_dict({e.env().state()}, e.env().robot()); });
  m.def("cpp_step_loop", &cpp_step_loop, py::arg("env"), py::arg("action"), py::arg("steps"),
        "Seconds for `steps` steps of the benchmark's loop, run in C++.");
  py::class_<CoreVectorEnv>(m, "VectorEnv")
      .def(py::init([](int n, int threads, py::kwargs kwargs) {
             py::dict options(kwargs);
             const std::uint64_t seed = take<std::uint64_t>(options, "seed", 0);
             return std::make_unique<CoreVectorEnv>(n, threads, parse_options(options, "VectorEnv"),
                                                    seed);
           }),
           py::arg("n"), py::arg("threads"))
      .def("reset", &CoreVectorEnv::reset, py::arg("seed") = py::none())
      .def("step", &CoreVectorEnv::step, py::arg("actions"))
      .def_property_readonly("num_envs", &CoreVectorEnv::size)
      .def_property_readonly("observation_size",
                             [](CoreVectorEnv& v) { return v.first().observation_size(); })
      .def_property_readonly("action_size",
                             [](CoreVectorEnv& v) { return v.first().action_size(); });
}

void bind_files(py::module_& m) {
  py::class_<CoreController>(m, "Controller")
      .def(py::init<std::filesystem::path, std::filesystem::path>(), py::arg("path"),
           py::arg("robot"))
      .def("run", &CoreController::run)
      .def_property_readonly(
          "kind", [](CoreController& c) { return std::string(kind_name(c.file().kind)); })
      .def_property_readonly("robot_name", [](CoreController& c) { return c.file().robot_name; })
      .def_property_readonly("layers", [](CoreController& c) { return c.file().layers; })
      .def_property_readonly("weights",
                             [](CoreController& c) {
                               return py::array_t<double>(
                                   static_cast<py::ssize_t>(c.file().weights.size()),
                                   c.file().weights.data());
                             })
      .def_property_readonly("mirrored", [](CoreController& c) { return c.file().spec.mirrored; })
      .def_property_readonly("features", [](CoreController& c) {
        return std::string(to_string(c.file().spec.features));
      });
  m.def("read_trajectory", &trajectory_dict, py::arg("path"));
  m.def("check_config", &check_config, py::arg("path"));
}

}  // namespace
}  // namespace gaitlab

PYBIND11_MODULE(_core, m) {
  m.doc() = "gaitlab's C++ core: the environment, controllers, file readers";
  m.attr("source_dir") = GAITLAB_SOURCE_DIR;  // where the shipped robots and controllers are
  gaitlab::register_errors(m);
  gaitlab::bind_env(m);
  gaitlab::bind_files(m);
}
