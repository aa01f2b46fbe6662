// sep-CMA-ES and OpenAI-ES: their parameters, their samples, the targets they reach on the
// sphere and Rosenbrock at n = 10, centred ranks, antithetic pairs, Adam's step, and states that
// continue bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>

#include "benchmarks/test_functions.h"
#include "evolution/config.h"
#include "evolution/openai_es.h"
#include "evolution/sep_cmaes.h"
#include "util/random.h"

namespace gaitlab {
namespace {

using Function = std::function<double(std::span<const double>)>;

// Runs `optimizer` on -f (it maximises) for `evaluations` function evaluations at most (whole
// generations) and returns the smallest f it sampled.
double minimise(Optimizer& optimizer, const Function& f, long evaluations) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> fitness(optimizer.ask().size());
  for (long done = 0; done + static_cast<long>(fitness.size()) <= evaluations;
       done += static_cast<long>(fitness.size())) {
    for (std::size_t k = 0; k < fitness.size(); ++k) {
      const double v = f(optimizer.ask()[k]);
      fitness[k] = -v;
      best = std::min(best, v);
    }
    optimizer.tell(fitness);
  }
  return best;
}

// Fitness of the sphere's negative for every sample of the current generation.
std::vector<double> sphere_fitness(const Optimizer& optimizer) {
  std::vector<double> f;
  for (const Genome& g : optimizer.ask()) f.push_back(-test_functions::sphere(g));
  return f;
}

// Two optimizers stepped alike stay alike, and one restored from the other's state mid-run
// continues bit for bit.
template <class Make>
void expect_state_round_trip(Make make) {
  auto a = make();
  for (int g = 0; g < 4; ++g) a->tell(sphere_fitness(*a));
  ByteWriter saved;
  a->save_state(saved);
  auto b = make();
  ByteReader in(saved.bytes());
  b->load_state(in);
  EXPECT_TRUE(in.at_end());
  EXPECT_EQ(b->generation(), 4);
  EXPECT_EQ(b->ask(), a->ask());
  EXPECT_EQ(b->best(), a->best());
  EXPECT_EQ(b->median(), a->median());
  EXPECT_EQ(*b->mean(), *a->mean());
  for (int g = 0; g < 4; ++g) {
    a->tell(sphere_fitness(*a));
    b->tell(sphere_fitness(*b));
  }
  EXPECT_EQ(b->ask(), a->ask());
  ByteWriter wa, wb;
  a->save_state(wa);
  b->save_state(wb);
  EXPECT_EQ(wa.bytes(), wb.bytes());
}

std::string load_error(Optimizer& into, const Optimizer& from) {
  ByteWriter w;
  from.save_state(w);
  ByteReader r(w.bytes());
  try {
    into.load_state(r);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "(no error)";
}

template <class F>
std::string invalid_argument_of(F make) {
  try {
    make();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// --- sep-CMA-ES ---------------------------------------------------------------------------

TEST(SepCmaes, DefaultsAreThePapers) {
  const SepCmaesStrategy s = sep_cmaes_strategy(SepCmaesParams{}, 3948);
  EXPECT_EQ(s.lambda, 28);  // 4 + floor(3 ln 3948) = 4 + floor(24.86)
  EXPECT_EQ(s.mu, 14);
  ASSERT_EQ(s.weights.size(), 14u);
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < 14; ++i) {
    if (i > 0) {
      EXPECT_LT(s.weights[i], s.weights[i - 1]);
    }
    EXPECT_NEAR(s.weights[i] / s.weights[0], (std::log(14.5) - std::log(i + 1.0)) / std::log(14.5),
                1e-12);
    sum += s.weights[i];
    sum_sq += s.weights[i] * s.weights[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.mu_eff, 1.0 / sum_sq);
  const double n = 3948.0, mu_eff = s.mu_eff;
  EXPECT_DOUBLE_EQ(s.c_c, 4.0 / (n + 4.0));
  EXPECT_DOUBLE_EQ(s.c_sigma, (mu_eff + 2.0) / (n + mu_eff + 3.0));
  EXPECT_DOUBLE_EQ(s.d_sigma, 1.0 + s.c_sigma);  // mu_eff - 1 < n + 1: the max term is 0
  // Hansen & Kern 2004's c_cov with mu_cov = mu_eff, times the paper's (n + 2) / 3.
  const double c_cov = (n + 2.0) / 3.0 *
                       (2.0 / (mu_eff * std::pow(n + std::sqrt(2.0), 2)) +
                        (1.0 - 1.0 / mu_eff) *
                            std::min(1.0, (2.0 * mu_eff - 1.0) / ((n + 2.0) * (n + 2.0) + mu_eff)));
  EXPECT_DOUBLE_EQ(s.c_1, c_cov / mu_eff);
  EXPECT_DOUBLE_EQ(s.c_mu, c_cov * (1.0 - 1.0 / mu_eff));
  EXPECT_NEAR(s.chi_n, std::sqrt(n), 0.02);

  const SepCmaesStrategy ten = sep_cmaes_strategy(SepCmaesParams{}, 10);
  EXPECT_EQ(ten.lambda, 10);  // 4 + floor(6.9)
  EXPECT_EQ(ten.mu, 5);
  SepCmaesParams set;
  set.lambda = 40;
  set.mu = 7;
  set.c_c = 0.5;
  set.c_1 = 0.0;
  const SepCmaesStrategy chosen = sep_cmaes_strategy(set, 10);
  EXPECT_EQ(chosen.lambda, 40);
  EXPECT_EQ(chosen.mu, 7);
  EXPECT_EQ(chosen.c_c, 0.5);
  EXPECT_EQ(chosen.c_1, 0.0);
}

TEST(SepCmaes, RejectsUnworkableParameters) {
  SepCmaesParams p;
  p.lambda = 6;
  p.mu = 7;
  EXPECT_EQ(invalid_argument_of([&] { SepCmaes(p, 10, 1); }),
            "algorithm.mu must be 0 (the default) or from 1 to lambda = 6");
  p = {};
  p.c_1 = 0.6;
  p.c_mu = 0.6;
  EXPECT_EQ(invalid_argument_of([&] { SepCmaes(p, 10, 1); }),
            "algorithm.c_1 + c_mu must be at most 1");
  p = {};
  p.c_sigma = 1.0;
  EXPECT_EQ(invalid_argument_of([&] { SepCmaes(p, 10, 1); }),
            "algorithm.c_sigma must be -1 (the default) or in (0, 1), got 1");
  EXPECT_EQ(invalid_argument_of([&] { SepCmaes(SepCmaesParams{}, 10, 1, Genome(9, 0.0)); }),
            "the start genome has 9 weights, the optimizer needs 10");
}

// Sample k of generation g is m + sigma sqrt(c) z with z from its own seed alone, whatever
// was drawn before it; the initial mean is N(0, init_sigma) from the kInitial seed.
TEST(SepCmaes, EachSampleComesFromItsOwnSeed) {
  SepCmaesParams p;
  p.init_sigma = 0.3;
  SepCmaes cma(p, 7, 42);
  Genome mean(7);
  std::mt19937_64 initial(derive_seed(42, SeedStream::kInitial, 0, 0));
  fill_gaussian(initial, 0.3, mean);
  EXPECT_EQ(*cma.mean(), mean);
  cma.tell(sphere_fitness(cma));
  for (int k : {5, 0, 3}) {
    std::mt19937_64 rng(derive_seed(42, SeedStream::kMutation, 1, k));
    Genome z(7);
    fill_gaussian(rng, 1.0, z);
    for (int i = 0; i < 7; ++i) {
      const double expected =
          (*cma.mean())[i] + cma.step_size() * (std::sqrt(cma.variances()[i]) * z[i]);
      EXPECT_EQ(cma.ask()[k][i], expected) << "sample " << k << " weight " << i;
    }
  }
}

TEST(SepCmaes, StartsFromTheStartGenome) {
  const Genome start = {0.5, -1.0, 2.0};
  SepCmaes cma(SepCmaesParams{}, 3, 1, start);
  EXPECT_EQ(*cma.mean(), start);
  EXPECT_FALSE(cma.has_report());
}

// Budgets from measurement: over seeds 1-10 the sphere (x0 = 1, sigma 0.5, lambda 10) first
// had a sample below 1e-8 after 1100-1290 evaluations; Rosenbrock (x0 = 0) below 1e-6 after
// 58770-65880 (sep-CMA-ES is slow on this non-separable function at small n, as the paper
// says). Each test allows about 1.5 times that.
TEST(SepCmaes, SphereBelow1e8Within2000Evaluations) {
  SepCmaesParams p;
  p.step_size = 0.5;
  SepCmaes cma(p, 10, 1, Genome(10, 1.0));
  EXPECT_LT(minimise(cma, test_functions::sphere, 2000), 1e-8);
}

TEST(SepCmaes, RosenbrockBelow1e6Within100000Evaluations) {
  SepCmaesParams p;
  p.step_size = 0.5;
  SepCmaes cma(p, 10, 1, Genome(10, 0.0));
  EXPECT_LT(minimise(cma, test_functions::rosenbrock, 100000), 1e-6);
}

// The step size grows on a linear slope (selection keeps pushing one way) and shrinks near an
// optimum: CSA at work.
TEST(SepCmaes, StepSizeGrowsOnASlopeAndShrinksAtAMinimum) {
  SepCmaesParams p;
  p.step_size = 0.1;
  SepCmaes slope(p, 10, 3);
  for (int g = 0; g < 30; ++g) {
    std::vector<double> f;
    for (const Genome& x : slope.ask()) f.push_back(x[0]);
    slope.tell(f);
  }
  EXPECT_GT(slope.step_size(), 1.0);
  SepCmaes bowl(p, 10, 3);
  minimise(bowl, test_functions::sphere, 3000);
  EXPECT_LT(bowl.step_size(), 1e-3);
}

TEST(SepCmaes, ReportsBestMedianAndMean) {
  SepCmaes cma(SepCmaesParams{}, 4, 9);
  const std::vector<Genome> samples = cma.ask();  // lambda = 8
  std::vector<double> f = {3, 1, 7, 5, 2, 8, 4, 6};
  cma.tell(f);
  EXPECT_EQ(cma.best(), samples[5]);
  EXPECT_EQ(cma.best_fitness(), 8.0);
  EXPECT_EQ(cma.median(), samples[5]);  // top_count(8, 0.15) = 1
  // The new mean is the old one plus sigma times the weighted steps of the best 4: it moved.
  EXPECT_NE(*cma.mean(), samples[0]);
}

TEST(SepCmaes, StateRoundTripContinuesBitExactly) {
  expect_state_round_trip([] { return std::make_unique<SepCmaes>(SepCmaesParams{}, 30, 5); });
}

TEST(SepCmaes, LoadStateRefusesAnotherConfiguration) {
  SepCmaes a(SepCmaesParams{}, 10, 1);
  SepCmaesParams other;
  other.step_size = 0.2;
  SepCmaes b(other, 10, 1);
  EXPECT_EQ(load_error(b, a),
            "sep-cmaes state: the algorithm parameters differ from the "
            "configuration");
  SepCmaes c(SepCmaesParams{}, 10, 2);
  EXPECT_EQ(load_error(c, a), "sep-cmaes state: seed differs from the configuration");
}

// --- OpenAI-ES ----------------------------------------------------------------------------

// The paper's code, compute_centered_ranks: ranks 0..n-1 in ascending order, / (n - 1) - 0.5.
// Ties share the mean of their ranks; NaN counts as -infinity.
TEST(OpenAiEs, CenteredRanksMatchThePapersOnAHandExample) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Ascending: NaN and -inf (ranks 0, 1: 0.5 each), 1 and 1 (2, 3: 2.5), 2 (4), 3 (5),
  // 5 (6), 9 (7); n - 1 = 7.
  const std::vector<double> f = {3, 1, 5, 1, nan, 9, 2, -inf};
  const std::vector<double> u = centered_ranks(f);
  const std::vector<double> expected = {5.0 / 7 - 0.5, 2.5 / 7 - 0.5, 6.0 / 7 - 0.5, 2.5 / 7 - 0.5,
                                        0.5 / 7 - 0.5, 0.5,           4.0 / 7 - 0.5, 0.5 / 7 - 0.5};
  ASSERT_EQ(u.size(), expected.size());
  for (std::size_t i = 0; i < u.size(); ++i) EXPECT_DOUBLE_EQ(u[i], expected[i]) << i;
  // Without ties it is the paper's formula exactly: the worst -0.5, the best +0.5.
  EXPECT_EQ(centered_ranks(std::vector<double>{10, -4, 2}), (std::vector<double>{0.5, -0.5, 0.0}));
  EXPECT_EQ(centered_ranks(std::vector<double>{7}), std::vector<double>{0.0});
}

// Samples 2j and 2j + 1 are theta + d and theta - d for one d = sigma eps_j: around theta = 0
// they are each other's negation, bit for bit (the sign bit and nothing else differs).
TEST(OpenAiEs, AntitheticPairsAreExactNegatives) {
  OpenAiEsParams p;
  p.population = 10;
  p.init_sigma = 0.0;
  OpenAiEs es(p, 50, 3);
  ASSERT_EQ(es.ask().size(), 10u);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 50; ++i) {
      const double plus = es.ask()[2 * j][i], minus = es.ask()[2 * j + 1][i];
      EXPECT_EQ(std::bit_cast<std::uint64_t>(plus) ^ std::bit_cast<std::uint64_t>(minus),
                std::uint64_t{1} << 63)
          << "pair " << j << " weight " << i;
      EXPECT_EQ(plus, p.sigma * es.noise(j)[i]);
    }
  }
  // Around any theta: the same perturbation added and subtracted.
  const Genome start(50, 0.75);
  OpenAiEs around(p, 50, 3, start);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 50; ++i) {
      const double d = p.sigma * around.noise(j)[i];
      EXPECT_EQ(around.ask()[2 * j][i], 0.75 + d);
      EXPECT_EQ(around.ask()[2 * j + 1][i], 0.75 - d);
    }
  }
}

// When both members of every pair score the same, the perturbations cancel exactly: without
// weight decay theta does not move by a single bit.
TEST(OpenAiEs, TiedPairsLeaveThetaUnchanged) {
  OpenAiEsParams p;
  p.population = 8;
  p.weight_decay = 0.0;
  const Genome start = {0.1, -0.2, 0.3, 0.4, -0.5};
  OpenAiEs es(p, 5, 1, start);
  es.tell(std::vector<double>{4, 4, 1, 1, 9, 9, 2, 2});
  EXPECT_EQ(*es.mean(), start);
}

// One step by hand: population 2, so u = (+0.5, -0.5) when the + sample is fitter, the
// gradient g = (0.5 eps - (-0.5) eps) / (2 sigma) = eps / (2 sigma), the loss gradient
// G = -g + wd theta, and Adam's first step theta - lr sqrt(1 - b2) / (1 - b1) m / (sqrt(v) + e)
// with m = (1 - b1) G, v = (1 - b2) G^2.
TEST(OpenAiEs, OneStepIsAdamOnTheRankGradient) {
  OpenAiEsParams p;
  p.population = 2;
  p.sigma = 0.1;
  p.learning_rate = 0.05;
  p.weight_decay = 0.01;
  const Genome theta = {1.0, -2.0, 0.5};
  OpenAiEs es(p, 3, 11, theta);
  const Genome eps = es.noise(0);
  es.tell(std::vector<double>{2.0, 1.0});  // the + sample is fitter
  for (int i = 0; i < 3; ++i) {
    const double g = -eps[i] / (2.0 * p.sigma) + p.weight_decay * theta[i];
    const double m = 0.1 * g, v = 0.001 * g * g;
    const double step = p.learning_rate * std::sqrt(0.001) / 0.1;
    EXPECT_NEAR((*es.mean())[i], theta[i] - step * m / (std::sqrt(v) + 1e-8), 1e-15) << i;
    // It moved towards the fitter sample (weight decay is much smaller than the rank term).
    EXPECT_GT(((*es.mean())[i] - theta[i]) * eps[i], 0.0) << i;
  }
}

TEST(OpenAiEs, RejectsAnOddPopulation) {
  OpenAiEsParams p;
  p.population = 7;
  EXPECT_EQ(invalid_argument_of([&] { OpenAiEs(p, 3, 1); }),
            "algorithm.population must be even and at least 2 (antithetic pairs), got 7");
}

// With a fixed sigma the mean jitters around the optimum by about Adam's step (0.01 per
// weight), so the targets are on theta and are what it can reach. Measured over seeds 1-6
// (population 20, the paper's sigma 0.02 and learning rate 0.01, no weight decay): the sphere
// from theta = 1 (f = 10) reached f(theta) < 1e-3 after 3180-3380 evaluations and stayed below
// 1.3e-3 from 5000 on; Rosenbrock from theta = 0 (f = 9) below 1 after 8220-8840 and stayed
// below 0.71 from 20000 on.
OpenAiEsParams es_for_test_functions() {
  OpenAiEsParams p;
  p.population = 20;
  p.weight_decay = 0.0;
  return p;
}

TEST(OpenAiEs, SphereMeanBelow3e3After5000Evaluations) {
  OpenAiEs es(es_for_test_functions(), 10, 1, Genome(10, 1.0));
  minimise(es, test_functions::sphere, 5000);
  EXPECT_LT(test_functions::sphere(*es.mean()), 3e-3);
}

TEST(OpenAiEs, RosenbrockMeanBelow2After20000Evaluations) {
  OpenAiEs es(es_for_test_functions(), 10, 1, Genome(10, 0.0));
  minimise(es, test_functions::rosenbrock, 20000);
  EXPECT_LT(test_functions::rosenbrock(*es.mean()), 2.0);
}

TEST(OpenAiEs, StateRoundTripContinuesBitExactly) {
  OpenAiEsParams p;
  p.population = 12;
  expect_state_round_trip([p] { return std::make_unique<OpenAiEs>(p, 30, 5); });
}

TEST(OpenAiEs, LoadStateRefusesAnotherConfiguration) {
  OpenAiEs a(OpenAiEsParams{}, 10, 1);
  OpenAiEsParams other;
  other.learning_rate = 0.02;
  OpenAiEs b(other, 10, 1);
  EXPECT_EQ(load_error(b, a),
            "openai-es state: the algorithm parameters differ from the configuration");
  OpenAiEs c(OpenAiEsParams{}, 11, 1);
  EXPECT_EQ(load_error(c, a), "openai-es state: genomes have 10 weights, the controller needs 11");
}

// --- every optimizer ------------------------------------------------------------------------

// make_optimizer starts each one from the start genome: simple's pool member 0 is the genome
// itself and the others lie around it; the ES optimizers' mean is the genome.
TEST(MakeOptimizer, EveryOptimizerStartsFromTheStartGenome) {
  const Genome start = {0.25, -0.5, 1.0, 2.0};
  AlgorithmConfig config;
  config.simple.init_sigma = 0.01;
  const auto simple = make_optimizer(config, 4, 7, start);
  EXPECT_EQ(simple->ask()[0], start);
  EXPECT_EQ(simple->mean(), nullptr);
  for (std::size_t i = 1; i < simple->ask().size(); ++i) {
    EXPECT_NE(simple->ask()[i], start);
    for (int w = 0; w < 4; ++w) EXPECT_NEAR(simple->ask()[i][w], start[w], 0.06);
  }
  for (Algorithm a : {Algorithm::kSepCmaes, Algorithm::kOpenAiEs}) {
    config.name = a;
    const auto es = make_optimizer(config, 4, 7, start);
    EXPECT_EQ(es->name(), to_string(a));
    ASSERT_NE(es->mean(), nullptr);
    EXPECT_EQ(*es->mean(), start);
  }
  // Without a start genome simple's pool is what it always was: N(0, init_sigma) throughout.
  config.name = Algorithm::kSimple;
  const auto plain = make_optimizer(config, 4, 7);
  std::mt19937_64 rng(derive_seed(7, SeedStream::kInitial, 0, 0));
  Genome first(4);
  fill_gaussian(rng, 0.01, first);
  EXPECT_EQ(plain->ask()[0], first);
}

}  // namespace
}  // namespace gaitlab
