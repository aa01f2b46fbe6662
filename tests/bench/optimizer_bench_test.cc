// optimizer_bench run as a user would: its table (rows, evaluations to the target, the rows
// pagmo does not run at n = 3948) and its errors. Its timings are not checked here.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/test_functions.h"
#include "evolution/sep_cmaes.h"
#include "tests/support/subprocess.h"
#include "util/random.h"

namespace gaitlab {
namespace {

using ::gaitlab::testing::ProgramResult;

ProgramResult bench(std::vector<std::string> args) {
  args.insert(args.begin(), GAITLAB_OPTIMIZER_BENCH);
  return ::gaitlab::testing::run_program(args);
}

// The cells of the table row that starts "| function | n | optimizer |", or none.
std::vector<std::string> row(const std::string& out, const std::string& function, int n,
                             const std::string& optimizer) {
  const std::string start = "| " + function + " | " + std::to_string(n) + " | " + optimizer + " |";
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(start, 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t from = 2;
    for (std::size_t bar; (bar = line.find(" | ", from)) != std::string::npos; from = bar + 3) {
      cells.push_back(line.substr(from, bar - from));
    }
    cells.push_back(line.substr(from, line.size() - from - 2));
    return cells;
  }
  return {};
}

// The column indices of the table (see optimizer_bench.cc, print_row).
constexpr int kToTarget = 6, kEvaluations = 8, kNote = 10;

// What the bench must report for sep-CMA-ES on the sphere at n = 10: the same run done here,
// from the bench's x0 (uniform in [-2, 2]^n from derive_seed(1, kInitial, 0, 0)), step size 1.
long sep_cmaes_evaluations_to_sphere_target() {
  std::mt19937_64 rng(derive_seed(1, SeedStream::kInitial, 0, 0));
  Genome x0(10);
  for (double& v : x0) v = -2.0 + 4.0 * uniform01(rng);
  SepCmaesParams p;
  p.step_size = 1.0;
  SepCmaes cma(p, 10, 1, x0);
  std::vector<double> fitness(cma.ask().size());
  double best = std::numeric_limits<double>::infinity();
  for (long evaluations = 0;;) {
    for (std::size_t k = 0; k < fitness.size(); ++k) {
      const double f = test_functions::sphere(cma.ask()[k]);
      best = std::min(best, f);
      fitness[k] = -f;
    }
    evaluations += static_cast<long>(fitness.size());
    if (best <= 1e-8) return evaluations;
    cma.tell(fitness);
  }
}

TEST(OptimizerBench, ReportsEvaluationsToTheTargetPerOptimizer) {
  const ProgramResult r =
      bench({"--dims", "10", "--functions", "sphere", "--max-evaluations", "3000"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::vector<std::string> cma = row(r.out, "sphere", 10, "sep-cmaes");
  ASSERT_EQ(cma.size(), 11u) << r.out;
  EXPECT_EQ(cma[kToTarget], std::to_string(sep_cmaes_evaluations_to_sphere_target()));
  EXPECT_EQ(cma[kNote], "stopped at the target");
  const std::vector<std::string> es = row(r.out, "sphere", 10, "openai-es");
  ASSERT_EQ(es.size(), 11u) << r.out;
  EXPECT_EQ(es[kToTarget], "not reached");  // a fixed sigma: 1e-8 is out of its reach
  EXPECT_EQ(es[kEvaluations], "3000");
  EXPECT_EQ(es[kNote], "stopped at the evaluation cap");
  for (const char* pagmo : {"pagmo-cmaes", "pagmo-xnes"}) {
    const std::vector<std::string> p = row(r.out, "sphere", 10, pagmo);
    ASSERT_EQ(p.size(), 11u) << pagmo << "\n" << r.out;
    EXPECT_NE(p[kEvaluations], "-") << pagmo;
  }
  // pagmo's full CMA-ES reaches the sphere's target within the cap as well.
  EXPECT_EQ(row(r.out, "sphere", 10, "pagmo-cmaes")[kNote], "stopped at the target");
  EXPECT_NE(r.out.find("load average at the start: "), std::string::npos);
}

TEST(OptimizerBench, PagmoIsNotRunAt3948AndTheRowSaysWhy) {
  const ProgramResult r = bench({"--dims", "3948", "--functions", "rastrigin", "--optimizers",
                                 "pagmo-cmaes,pagmo-xnes", "--dense-3948", "skip"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* pagmo : {"pagmo-cmaes", "pagmo-xnes"}) {
    const std::vector<std::string> p = row(r.out, "rastrigin", 3948, pagmo);
    ASSERT_EQ(p.size(), 11u) << r.out;
    EXPECT_EQ(p[kEvaluations], "-");
    EXPECT_EQ(p[kNote].rfind("not run: O(n^3) work a generation", 0), 0u) << p[kNote];
  }
}

TEST(OptimizerBench, BadOptionIsOneLineOnStderr) {
  const ProgramResult r = bench({"--optimizers", "cma"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("optimizer_bench: --optimizers: cma not in", 0), 0u) << r.err;
  const ProgramResult help = bench({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--dense-3948"), std::string::npos);
}

}  // namespace
}  // namespace gaitlab
