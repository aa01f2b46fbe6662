// learn: learns a controller for a robot by Q-learning (learning/run.h says what the run folder
// holds).
//   learn --robot FILE --backend NAME --method qnet|qtree --out DIR [--config FILE]
//         [--episodes N] [--threads N] [--seed S]
//   learn --resume DIR [--episodes N] [--threads N]   (or --out DIR --resume)
#include <unistd.h>

#include <iostream>

#include "apps/cli.h"
#include "learning/config.h"
#include "learning/run.h"
#include "util/interrupt.h"
#include "util/thread_pool.h"

namespace {

struct Flags {
  std::string robot, backend, method, config, out, resume_dir;
  int episodes = -1, threads = -1;
  std::uint64_t seed = 0;
  bool help_config = false;
  CLI::Option *robot_opt = nullptr, *backend_opt = nullptr, *method_opt = nullptr,
              *config_opt = nullptr, *out_opt = nullptr, *episodes_opt = nullptr,
              *threads_opt = nullptr, *seed_opt = nullptr, *resume_opt = nullptr;
};

void add_options(CLI::App& app, Flags& f) {
  f.robot_opt = app.add_option("--robot", f.robot, "Robot file (TOML); --resume: the run's")
                    ->check(CLI::ExistingFile);
  f.backend_opt = gaitlab::add_backend_option(app, f.backend, false)->required(false);
  f.backend_opt->description(f.backend_opt->get_description() + "; --resume: the run's");
  f.method_opt = app.add_option("--method", f.method,
                                "qnet: the network Q-learner (the seed paper's, with replay and a "
                                "target network as options); qtree: regression trees ([qtree] "
                                "learner: the paper's model tree, or fitted Q-iteration with "
                                "xgboost); --resume: the run's")
                     ->check(CLI::IsMember({"qnet", "qtree"}));
  f.config_opt = app.add_option("--config", f.config,
                                "Learn config (TOML); default: the built-in values (--resume: "
                                "the run's)")
                     ->check(CLI::ExistingFile);
  f.out_opt = app.add_option("--out", f.out, "Run folder")->check(gaitlab::writable_folder());
  f.episodes_opt = app.add_option("--episodes", f.episodes,
                                  "Episodes in all, at most 1e8 (overrides the config)")
                       ->check(gaitlab::number_in(0, gaitlab::kMaxEpisodes));
  f.threads_opt = app.add_option("--threads", f.threads,
                                 "Worker threads, at most 256; 0 = all cores (overrides the "
                                 "config; the learners are sequential: it changes nothing)")
                      ->check(gaitlab::number_in(0, gaitlab::kMaxThreads));
  f.seed_opt = app.add_option("--seed", f.seed, "Run seed (overrides the config)");
  f.resume_opt = app.add_option("--resume", f.resume_dir,
                                "Continue the run in DIR (or --out) from its checkpoint, with "
                                "its robot, backend and config")
                     ->expected(0, 1)
                     ->type_name("[DIR]")
                     ->check(gaitlab::writable_folder());
  app.add_flag("--help-config", f.help_config,
               "Print every key of the learn config with its default, limits and meaning, and "
               "exit");
}

// A new run needs --robot, --backend, --method and --out; a resume one run folder.
void check_required(Flags& f) {
  if (f.help_config) return;
  const bool resume = f.resume_opt->count() > 0;
  if (!resume && !*f.robot_opt) throw CLI::RequiredError("--robot");
  if (!resume && !*f.backend_opt) throw CLI::RequiredError("--backend");
  if (!resume && !*f.method_opt) throw CLI::RequiredError("--method");
  gaitlab::resolve_run_folder(resume, *f.out_opt, f.resume_dir, f.out);
}

gaitlab::LearnOptions learn_options(const Flags& f) {
  gaitlab::LearnOptions o;
  if (*f.robot_opt) o.robot = f.robot;
  if (*f.backend_opt) o.backend = f.backend;
  if (*f.method_opt) o.method = f.method;
  if (*f.config_opt) o.config = f.config;
  o.out = f.out;
  if (*f.episodes_opt) o.episodes = f.episodes;
  if (*f.threads_opt) o.threads = f.threads;
  if (*f.seed_opt) o.seed = f.seed;
  o.resume = f.resume_opt->count() > 0;
  o.live = ::isatty(STDOUT_FILENO) != 0;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Learns a controller for a robot by Q-learning (the seed paper's second half), writing "
      "config, log, the learned policy and checkpoints into --out.",
      "learn");
  app.footer(
      "A new run needs --robot, --backend, --method and --out. A run folder is enough to resume "
      "it: learn --resume DIR takes the robot (DIR/robot.toml), the backend (DIR/checkpoint.bin) "
      "and the config (DIR/config.toml) from it; --episodes and --threads may change. Ctrl-C "
      "drops the batch of episodes going on: the folder keeps the one before. The learned policy "
      "is DIR/policy.controller.toml, which simulate, evaluate, render and bench-physics take as "
      "--controller. "
      "Every config key with its default: learn --help-config.");
  Flags flags;
  add_options(app, flags);
  app.final_callback([&] { check_required(flags); });
  int code = 0;
  const int rc = gaitlab::run_program(app, argc, argv, [&] {
    if (flags.help_config) {
      std::cout << gaitlab::describe_learn_config();
      return;
    }
    const gaitlab::CatchInterrupts interrupts;
    code = gaitlab::run_learn(learn_options(flags), std::cout);
  });
  return rc != 0 ? rc : code;
}
