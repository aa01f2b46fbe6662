// optimizer_bench: gaitlab's optimizers for thousands of weights against pagmo2's, side by side
// in one run, on the sphere, Rosenbrock and Rastrigin (benchmarks/test_functions.h) at n = 10,
// 100 and 3948 (the humanoid's 26-74-26 network):
//   sep-cmaes    gaitlab's sep-CMA-ES (evolution/sep_cmaes.h), the paper's defaults
//   openai-es    gaitlab's OpenAI-ES (evolution/openai_es.h), the paper's sigma and Adam rate
//   pagmo-cmaes  pagmo::cmaes, full-covariance CMA-ES (Hansen's purecmaes), memory on
//   pagmo-xnes   pagmo::xnes, exponential natural evolution strategies, memory on
// Every optimizer starts from the same x0 (uniform in [-2, 2]^n from the seed) with step size 1
// (pagmo: sigma0 = 1 / 10 of the bounds [-5, 5], which only scale its initial step), and is
// run for whole generations until its best sample reaches the function's target, or the
// evaluation cap, or the wall-time cap. Per (function, n, optimizer) it reports the
// evaluations to the target, the best value sampled, and the optimizer's own time per
// generation apart from evaluation (median over the generations): gaitlab's, the time of
// tell() (ask() returns what tell() made); pagmo's, the time of an evolve() of one generation
// minus the time spent inside the problem's fitness() in it.
//
// Full CMA-ES and xNES keep n x n matrices (125 MB each at n = 3948) and do O(n^3) work a
// generation in pagmo (cmaes: sigma * B * D * z is evaluated as a matrix product, once per
// sample; xnes: a matrix exponential and A * exp(dA)), so at n = 3948 they are not run: with
// --dense-3948 estimate (the default) the bench times one 3948 x 3948 matrix product and one
// symmetric eigendecomposition in Eigen (the library pagmo uses) and reports those instead.
//
// Usage: optimizer_bench [--dims 10,100,3948] [--functions sphere,rosenbrock,rastrigin]
//            [--optimizers sep-cmaes,openai-es,pagmo-cmaes,pagmo-xnes] [--seed S]
//            [--max-evaluations N] [--max-seconds T] [--dense-3948 estimate|skip]
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "benchmarks/test_functions.h"
#include "evolution/openai_es.h"
#include "evolution/sep_cmaes.h"
#include "util/format.h"
#include "util/random.h"

namespace {

using Clock = std::chrono::steady_clock;
using gaitlab::Genome;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Function {
  std::string name;
  double (*f)(std::span<const double>);
  double target;  // reached when the best sample is at or below it
};

const std::vector<Function> kFunctions = {
    {"sphere", gaitlab::test_functions::sphere, 1e-8},
    {"rosenbrock", gaitlab::test_functions::rosenbrock, 1e-6},
    {"rastrigin", gaitlab::test_functions::rastrigin, 1.0},
};

struct Limits {
  long evaluations = 0;
  double seconds = 0.0;
};

// One row of the table.
struct Row {
  std::string function;
  int n = 0;
  std::string optimizer;
  int population = 0;
  double start = 0.0;   // f(x0): every optimizer's mean starts there (x0 itself is not sampled)
  long to_target = -1;  // evaluations until the target was reached; -1 = not reached
  double best = std::numeric_limits<double>::infinity();
  long evaluations = 0;
  double own_ms = 0.0;     // median per generation, evaluation left out
  bool estimated = false;  // not run: own_ms is a lower bound from measured dense operations
  std::string note;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

Genome start_point(int n, std::uint64_t seed) {
  std::mt19937_64 rng(gaitlab::derive_seed(seed, gaitlab::SeedStream::kInitial, 0, 0));
  Genome x(n);
  for (double& v : x) v = -2.0 + 4.0 * gaitlab::uniform01(rng);
  return x;
}

// Why a run stopped, once it has.
std::string stop_reason(const Row& row, const Function& f, const Limits& limits,
                        Clock::time_point start) {
  if (row.best <= f.target) return "target";
  if (row.evaluations >= limits.evaluations) return "evaluation cap";
  if (seconds_since(start) >= limits.seconds) return "time cap";
  return "";
}

// A gaitlab optimizer: evaluate ask(), time tell(), until the target or a cap.
Row run_gaitlab(gaitlab::Optimizer& opt, const Function& f, const Limits& limits) {
  Row row;
  row.population = static_cast<int>(opt.ask().size());
  std::vector<double> fitness(opt.ask().size());
  std::vector<double> tell_ms;
  const auto start = Clock::now();
  while (true) {
    for (std::size_t k = 0; k < fitness.size(); ++k) {
      const double v = f.f(opt.ask()[k]);
      fitness[k] = -v;  // the optimizers maximise
      row.best = std::min(row.best, v);
    }
    row.evaluations += static_cast<long>(fitness.size());
    if (row.to_target < 0 && row.best <= f.target) row.to_target = row.evaluations;
    const auto t = Clock::now();
    opt.tell(fitness);
    tell_ms.push_back(1e3 * seconds_since(t));
    row.note = stop_reason(row, f, limits, start);
    if (!row.note.empty()) break;
  }
  row.own_ms = median(tell_ms);
  return row;
}

// The test function as a pagmo user-defined problem; the time inside fitness() is summed into
// *clock (pagmo copies the problem, the pointer stays).
struct PagmoProblem {
  const Function* function = nullptr;
  int n = 0;
  double* clock = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const auto t = Clock::now();
    const double v = function->f(x);
    *clock += seconds_since(t);
    return {v};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, -5.0), pagmo::vector_double(n, 5.0)};
  }
};

// A pagmo algorithm of one generation per evolve() (memory on), from a population of
// `lambda` copies of x0, whose best pagmo takes as its initial mean.
Row run_pagmo(pagmo::algorithm algorithm, const Function& f, const Genome& x0, int lambda,
              const Limits& limits) {
  double eval_s = 0.0;
  pagmo::population pop(pagmo::problem(PagmoProblem{&f, static_cast<int>(x0.size()), &eval_s}));
  for (int i = 0; i < lambda; ++i) pop.push_back(x0);
  const auto fevals0 = pop.get_problem().get_fevals();
  Row row;
  row.population = lambda;
  std::vector<double> own_ms;
  const auto start = Clock::now();
  while (true) {
    const double eval_before = eval_s;
    const auto before = pop.get_problem().get_fevals();
    const auto t = Clock::now();
    pop = algorithm.evolve(pop);
    own_ms.push_back(1e3 * (seconds_since(t) - (eval_s - eval_before)));
    const auto fevals = pop.get_problem().get_fevals();
    row.evaluations = static_cast<long>(fevals - fevals0);
    row.best = std::min(row.best, pop.champion_f()[0]);
    if (row.to_target < 0 && row.best <= f.target) row.to_target = row.evaluations;
    if (fevals == before) {
      row.note = "pagmo stopped (its tolerances)";
      break;
    }
    row.note = stop_reason(row, f, limits, start);
    if (!row.note.empty()) break;
  }
  row.own_ms = median(own_ms);
  return row;
}

// The seconds of one n x n matrix product and one symmetric eigendecomposition in Eigen.
struct DenseCost {
  double gemm_s = 0.0;
  double eigen_s = 0.0;
};

DenseCost measure_dense(int n) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n), b = Eigen::MatrixXd::Random(n, n);
  DenseCost cost;
  auto t = Clock::now();
  const Eigen::MatrixXd c = a * b;
  cost.gemm_s = seconds_since(t);
  const Eigen::MatrixXd spd = c * c.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  t = Clock::now();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(spd);
  cost.eigen_s = seconds_since(t);
  if (solver.info() != Eigen::Success) throw std::runtime_error("eigendecomposition failed");
  return cost;
}

struct Options {
  std::vector<int> dims = {10, 100, 3948};
  std::vector<std::string> functions = {"sphere", "rosenbrock", "rastrigin"};
  std::vector<std::string> optimizers = {"sep-cmaes", "openai-es", "pagmo-cmaes", "pagmo-xnes"};
  std::uint64_t seed = 1;
  long max_evaluations = 0;  // 0 = the default cap of each n
  double max_seconds = 60.0;
  std::string dense = "estimate";
};

// Evaluations at most: 200000 at n <= 100, 100000 at n = 3948 (the sep-CMA-ES generation,
// about 3 ms of its own, then dominates).
long evaluation_cap(const Options& o, int n) {
  if (o.max_evaluations > 0) return o.max_evaluations;
  return n <= 100 ? 200000 : 100000;
}

// OpenAI-ES's samples per generation: 20 antithetic pairs, a little more than CMA-ES's 28 at
// n = 3948 (the paper's method wants many; its gradient is an average over them).
constexpr int kOpenAiEsPopulation = 40;

// pagmo's full-covariance optimizers at n > 1000, not run: what one generation costs, from the
// measured dense operations (own_ms a lower bound).
Row dense_estimate(Row row, const std::string& name, int n, const std::optional<DenseCost>& dense) {
  const std::string size = std::to_string(n) + " x " + std::to_string(n);
  row.estimated = true;
  if (!dense) {
    row.note = "not run: O(n^3) work a generation (--dense-3948 skip: not measured)";
    return row;
  }
  const std::string gemm = gaitlab::format_double(std::round(10 * dense->gemm_s) / 10);
  if (name == "pagmo-cmaes") {
    row.own_ms = 1e3 * (row.population + 1) * dense->gemm_s;
    row.note = "not run: a generation makes " + std::to_string(row.population + 1) +
               " products of " + size + " matrices (sigma B D z per sample, and its xtol check), " +
               gemm + " s each, and every ~25 generations an eigendecomposition, " +
               gaitlab::format_double(std::round(10 * dense->eigen_s) / 10) + " s (both measured)";
  } else {
    row.own_ms = 1e3 * dense->gemm_s;
    row.note = "not run: a generation computes the exponential of a " + size +
               " matrix and its product with A, " + gemm + " s for the product alone (measured)";
  }
  return row;
}

Row run_cell(const Options& o, const Function& f, int n, const std::string& name,
             const std::optional<DenseCost>& dense) {
  const Genome x0 = start_point(n, o.seed);
  const Limits limits{evaluation_cap(o, n), o.max_seconds};
  const int lambda = gaitlab::sep_cmaes_strategy(gaitlab::SepCmaesParams{}, n).lambda;
  const auto seed32 = static_cast<unsigned>(o.seed);
  Row row;
  if (name == "sep-cmaes") {
    gaitlab::SepCmaesParams p;
    p.step_size = 1.0;
    gaitlab::SepCmaes opt(p, n, o.seed, x0);
    row = run_gaitlab(opt, f, limits);
  } else if (name == "openai-es") {
    gaitlab::OpenAiEsParams p;  // the paper's sigma 0.02 and learning rate 0.01
    p.population = kOpenAiEsPopulation;
    p.weight_decay = 0.0;  // not a network: no reason to pull x to 0
    gaitlab::OpenAiEs opt(p, n, o.seed, x0);
    row = run_gaitlab(opt, f, limits);
  } else if (n > 1000) {
    row.population = lambda;
    row = dense_estimate(row, name, n, dense);
  } else if (name == "pagmo-cmaes") {
    row = run_pagmo(
        pagmo::algorithm(pagmo::cmaes(1, -1, -1, -1, -1, 0.1, 0.0, 0.0, true, false, seed32)), f,
        x0, lambda, limits);
  } else {
    row =
        run_pagmo(pagmo::algorithm(pagmo::xnes(1, -1, -1, -1, 0.1, 0.0, 0.0, true, false, seed32)),
                  f, x0, lambda, limits);
  }
  return row;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

std::string number(double v) {
  if (std::isinf(v)) return "inf";
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

void print_row(const Row& r, const Function& f) {
  const bool ran = r.evaluations > 0;
  std::string own = "-";
  if (r.own_ms > 0) own = (r.estimated ? ">= " : "") + number(r.own_ms);
  const std::vector<std::string> cells = {r.function,
                                          std::to_string(r.n),
                                          r.optimizer,
                                          std::to_string(r.population),
                                          number(r.start),
                                          number(f.target),
                                          !ran               ? "-"
                                          : r.to_target >= 0 ? std::to_string(r.to_target)
                                                             : "not reached",
                                          ran ? number(r.best) : "-",
                                          ran ? std::to_string(r.evaluations) : "-",
                                          own,
                                          ran ? "stopped at the " + r.note : r.note};
  for (const std::string& c : cells) std::cout << "| " << c << " ";
  std::cout << "|\n" << std::flush;
}

const Function& function_named(const std::string& name) {
  for (const Function& f : kFunctions) {
    if (f.name == name) return f;
  }
  throw std::invalid_argument("unknown function '" + name + "'");  // --functions checked it
}

void run(const Options& o, const std::string& command) {
  std::cout << "# optimizer_bench\n\n`" << command
            << "`\n\nload average at the start: " << load_average() << "; seed " << o.seed
            << "; caps: "
            << (o.max_evaluations > 0 ? std::to_string(o.max_evaluations) + " evaluations"
                                      : std::string("200000 evaluations at n <= 100, 100000 at "
                                                    "n = 3948"))
            << ", " << number(o.max_seconds) << " s per run\n\n";
  std::optional<DenseCost> dense;
  const bool big =
      std::find_if(o.dims.begin(), o.dims.end(), [](int n) { return n > 1000; }) != o.dims.end();
  if (big && o.dense == "estimate") dense = measure_dense(3948);
  std::cout << "| function | n | optimizer | samples/generation | f(x0) | target | evaluations "
               "to target | best f | evaluations | own ms/generation | note |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> sep_3948;  // sep-CMA-ES's own ms per generation at n = 3948
  for (const std::string& name : o.functions) {
    const Function& f = function_named(name);
    for (int n : o.dims) {
      for (const std::string& optimizer : o.optimizers) {
        Row row = run_cell(o, f, n, optimizer, dense);
        row.function = f.name;
        row.n = n;
        row.optimizer = optimizer;
        row.start = f.f(start_point(n, o.seed));
        print_row(row, f);
        if (optimizer == "sep-cmaes" && n == 3948) sep_3948.push_back(row.own_ms);
      }
    }
  }
  if (!sep_3948.empty()) {
    std::cout << "\nsep-CMA-ES at n = 3948, its own work per generation (ask + tell, without "
                 "evaluating): median "
              << number(median(sep_3948)) << " ms over its " << sep_3948.size()
              << " runs (the requirement: under 5 ms)\n";
  }
  std::cout << "\nload average at the end: " << load_average() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "optimizer_bench: sep-CMA-ES and OpenAI-ES (gaitlab's) against pagmo2's cmaes and xnes "
      "on the sphere, Rosenbrock and Rastrigin; prints a markdown table "
      "(benchmarks/OPTIMIZERS.md)",
      "optimizer_bench");
  Options o;
  app.add_option("--dims", o.dims, "Dimensions (default 10 100 3948)")
      ->delimiter(',')
      ->check(CLI::Range(2, 1000000));
  app.add_option("--functions", o.functions, "sphere, rosenbrock, rastrigin (default all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"sphere", "rosenbrock", "rastrigin"}));
  app.add_option("--optimizers", o.optimizers,
                 "sep-cmaes, openai-es, pagmo-cmaes, pagmo-xnes (default all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"sep-cmaes", "openai-es", "pagmo-cmaes", "pagmo-xnes"}));
  app.add_option("--seed", o.seed, "Seed of x0 and of every optimizer (default 1)");
  app.add_option("--max-evaluations", o.max_evaluations,
                 "Evaluation cap of every run (default 200000 at n <= 100, 100000 above)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-seconds", o.max_seconds,
                 "Wall-time cap of every run (default 60, at most 86400)")
      ->check(gaitlab::positive_up_to(86400.0));
  app.add_option("--dense-3948", o.dense,
                 "estimate: time one 3948^2 matrix product and eigendecomposition for pagmo's "
                 "rows at n > 1000 (default); skip: do not")
      ->check(CLI::IsMember({"estimate", "skip"}));
  return gaitlab::run_program(app, argc, argv, [&] {
    std::string command = "optimizer_bench";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    run(o, command);
  });
}
