// scripts/campaign, run as a user runs it: one seed of one generation of the paper's evolution,
// scored on every engine with anchoring off and on, summarised; its progress report; its errors.
// The engines come from the registry, as the script gets them from the programs (simulate
// --list-backends): no engine is named here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "physics/registry.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::read;
using testing::run_program;

const std::string kCampaign = std::string(GAITLAB_SOURCE_DIR) + "/scripts/campaign";
const std::string kBuild = GAITLAB_BUILD_DIR;

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string field; std::getline(s, field, sep);) out.push_back(field);
  return out;
}

// The engine the test evolves on: the registry's first (the fastest to evolve on today).
const std::string& home_engine() {
  return backend_names().front();
}

// The engines of the summary's columns: the home engine first, then the others in the
// registry's order.
std::vector<std::string> engines() {
  std::vector<std::string> out = {home_engine()};
  for (const std::string& name : backend_names()) {
    if (name != home_engine()) out.push_back(name);
  }
  return out;
}

// evaluate's row for (backend, anchoring) in a run's score.json.
const nlohmann::json* row_of(const nlohmann::json& score, const std::string& backend,
                             bool anchoring) {
  for (const nlohmann::json& r : score) {
    if (r["backend"] == backend && r["anchoring"] == anchoring) return &r;
  }
  return nullptr;
}

class CampaignScript : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gaitlab_campaign_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  testing::ProgramResult campaign(std::vector<std::string> extra) const {
    std::vector<std::string> argv = {"/bin/bash", kCampaign,     "--build",   kBuild,
                                     "--out",     dir_.string(), "--backend", home_engine()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_program(argv);
  }
  // A run of a few short episodes in pools a hair's breadth around the start genome (a mirrored
  // network with a clock, as the walkers have): what costs is the scoring after it.
  fs::path tiny_config() const {
    const fs::path p = dir_ / "tiny.toml";
    std::ofstream(p) << "seed = 1\ngenerations = 1\n[algorithm]\nname = \"simple\"\npool = 3\n"
                        "elite = 1\nmutated = 2\ninit_sigma = 1e-12\n[network]\nmirrored = true\n"
                        "clock_period = 1.0\n[fitness]\nstand_generations = 0\n[episode]\n"
                        "seconds = 0.5\n";
    return p;
  }
  fs::path dir_;
};

TEST_F(CampaignScript, OneGenerationIsScoredOnEveryEngineAndSummarised) {
  const auto r = campaign({"--seeds", "1", "--generations", "1", "--variants", "paper"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path run = dir_ / "paper" / "seed-1";
  for (const char* f : {"log.csv", "best.controller.toml", "score.json"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
  // The score covers every engine, anchoring off and on.
  const nlohmann::json score = nlohmann::json::parse(read(run / "score.json"));
  EXPECT_EQ(score.size(), 2 * backend_names().size());
  for (const std::string& b : backend_names()) {
    for (bool a : {false, true}) EXPECT_NE(row_of(score, b, a), nullptr) << b << " " << a;
  }

  // Five columns per engine and anchoring, named after them, the home engine first.
  std::string header = "variant,seed,generations,best_fitness";
  for (const std::string& b : engines()) {
    for (const char* a : {"off", "on"}) {
      for (const char* m : {"distance_m", "foot_changes", "head_high_s", "foot_slip_m", "walker"}) {
        header += "," + b + "_" + a + "_" + m;
      }
    }
  }
  header += ",walks_everywhere";
  const std::vector<std::string> lines = split(read(dir_ / "summary.csv"), '\n');
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], header);
  const std::vector<std::string> row = split(lines[1], ',');
  ASSERT_EQ(row.size(), 5 + 10 * engines().size()) << lines[1];
  EXPECT_EQ(row[0], "paper");
  EXPECT_EQ(row[1], "1");
  EXPECT_EQ(row[2], "1");  // generations done
  // The stand stage's best fitness is the best genome's seconds upright, which evaluate
  // measures again in the same episode (anchoring off, the paper's world).
  EXPECT_NEAR(std::stod(row[3]), (*row_of(score, home_engine(), false))["upright_s"].get<double>(),
              1e-9)
      << lines[1];

  // Every number is evaluate's, in its column; one generation walks nowhere.
  std::size_t i = 4;
  for (const std::string& b : engines()) {
    for (bool a : {false, true}) {
      const nlohmann::json& s = *row_of(score, b, a);
      for (const char* key : {"distance_m", "foot_changes", "head_high_s", "foot_slip_m"}) {
        EXPECT_DOUBLE_EQ(std::stod(row[i++]), s[key].get<double>()) << b << " " << a << key;
      }
      EXPECT_EQ(row[i++], "0") << b << " " << a;
    }
  }
  EXPECT_EQ(row[i], "0");

  const std::string md = read(dir_ / "summary.md");
  std::string md_heading = "| variant | seed | generations | best fitness |";
  for (const std::string& b : engines()) md_heading += " " + b + "_off | " + b + "_on |";
  EXPECT_NE(md.find(md_heading + " walks everywhere |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| paper | 1 |"), std::string::npos) << md;
  EXPECT_NE(r.out.find("campaign: results in " + dir_.string()), std::string::npos) << r.out;
}

TEST_F(CampaignScript, ScoreOnlySkipsRunsNotStartedAndEvolvesNothing) {
  const auto r = campaign({"--seeds", "1", "--variants", "walk", "--score-only"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("walk/seed-1: not started"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "walk" / "seed-1"));
  EXPECT_EQ(split(read(dir_ / "summary.csv"), '\n').size(), 1u);  // the header only
}

TEST_F(CampaignScript, AStagedVariantStartsEachStageFromTheBestOfTheOneBefore) {
  const auto r = campaign({"--seeds", "1", "--generations", "1", "--variants", "paper+paper+walk"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path variant = dir_ / "paper+paper+walk";
  const std::string second = read(variant / "seed-1.stage2.config.toml");
  EXPECT_NE(second.find("\n[algorithm]\nstart_from = \"seed-1.stage1/best.controller.toml\""),
            std::string::npos)
      << second;
  const std::string config = read(variant / "seed-1.config.toml");
  EXPECT_NE(config.find("\n[algorithm]\nstart_from = \"seed-1.stage2/best.controller.toml\""),
            std::string::npos)
      << config;
  EXPECT_NE(config.find("progress = \"planted\""), std::string::npos) << config;  // walk.toml's
  // Each stage's pool holds the stage before's best unchanged (member 0), which stands as long
  // again in the same world (the stand stage of paper.toml and walk.toml): its best is at least
  // the one before's.
  const auto best = [](const std::string& log) {
    return std::stod(split(split(log, '\n').back(), ',')[2]);
  };
  EXPECT_GE(best(read(variant / "seed-1.stage2" / "log.csv")),
            best(read(variant / "seed-1.stage1" / "log.csv")));
  EXPECT_GE(best(read(variant / "seed-1" / "log.csv")),
            best(read(variant / "seed-1.stage2" / "log.csv")));
  EXPECT_TRUE(fs::exists(variant / "seed-1" / "score.json"));
  const std::vector<std::string> lines = split(read(dir_ / "summary.csv"), '\n');
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].rfind("paper+paper+walk,1,1,", 0), 0u) << lines[1];
}

TEST_F(CampaignScript, BadArgumentsAreOneLineAndExit2) {
  auto r = campaign({"--variants", "bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "campaign: unknown variant 'bogus' (no evolution/configs/bogus.toml)\n");
  r = campaign({"--variants", "paper+bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "campaign: unknown variant 'bogus' (no evolution/configs/bogus.toml)\n");
  r = campaign({"--bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "campaign: unknown argument '--bogus' (see --help)\n");
  r = campaign({"--variants", "paper+recipe"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "campaign: the recipe is a variant of its own, not a stage of 'paper+recipe'\n");
  r = campaign({"--recipe-generations", "300 60 30"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "campaign: --recipe-generations wants four whole numbers >= 1, not '300 60 30'\n");
  r = campaign({"--recipe-attempts", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "campaign: --recipe-attempts wants a whole number >= 1, not '0'\n");
  for (const std::string& engine : backend_names()) {
    if (engine == "box2d") continue;
    r = campaign({"--backend", engine, "--variants", "paper recipe"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err,
              "campaign: the recipe evolves on box2d; leave it out of --variants with "
              "--backend " +
                  engine + "\n");
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

// scripts/harden-anchors: a walk evolved on against anchors that harden stage by stage.
class HardenAnchorsScript : public CampaignScript {
 protected:
  testing::ProgramResult harden(std::vector<std::string> extra) const {
    std::vector<std::string> argv = {"/bin/bash", kHarden, "--build", kBuild};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_program(argv);
  }
  // The arguments of a ladder into `out` from a walker on anchors of 80 N that falls on firm
  // ones (evolution/pilots/README.md), one generation a stage in tiny pools, then `extra`.
  std::vector<std::string> from_walker(const fs::path& out, std::vector<std::string> extra) const {
    std::vector<std::string> args = {
        "--start",
        std::string(GAITLAB_SOURCE_DIR) + "/evolution/pilots/four-engine-walker.controller.toml",
        "--out",
        out.string(),
        "--generations",
        "1",
        "--config",
        tiny_config().string(),
        "--threads",
        "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  // harden-anchors run again with `args` once it has ended: no error, and `run` (a stage's
  // folder) evolved no further.
  void expect_again_evolves_nothing(const std::vector<std::string>& args,
                                    const fs::path& run) const {
    const std::string log = read(run / "log.csv");
    const auto again = harden(args);
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_EQ(read(run / "log.csv"), log);
  }
  static inline const std::string kHarden =
      std::string(GAITLAB_SOURCE_DIR) + "/scripts/harden-anchors";
};

TEST_F(HardenAnchorsScript, EachStageStartsFromTheLastBestWithItsAnchorsAndIsScored) {
  const std::string start =
      std::string(GAITLAB_SOURCE_DIR) + "/evolution/pilots/box2d-bullet-walker.controller.toml";
  const std::vector<std::string> args = {"--start",  start,    "--out",         dir_.string(),
                                         "--forces", "30 inf", "--generations", "1"};
  const auto r = harden(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string first = read(dir_ / "30.config.toml");
  EXPECT_NE(first.find("\n[algorithm]\nstart_from = \"start.controller.toml\""), std::string::npos)
      << first;
  EXPECT_NE(first.find("\n[physics]\nanchor_max_force = 30.0"), std::string::npos) << first;
  const std::string second = read(dir_ / "inf.config.toml");
  EXPECT_NE(second.find("start_from = \"30/best.controller.toml\""), std::string::npos) << second;
  EXPECT_NE(second.find("anchor_max_force = inf"), std::string::npos) << second;
  // The resolved config of the run says the stage's anchors.
  EXPECT_NE(read(dir_ / "30" / "config.toml").find("anchor_max_force = 30.0"), std::string::npos);
  std::vector<std::string> rows = split(read(dir_ / "stages.csv"), '\n');
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            "stage,force_n,generations,best_fitness,anchored_at_force,anchored_firm,"
            "walks_at_force");
  EXPECT_EQ(rows[1].rfind("30,30,1,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("inf,inf,1,", 0), 0u) << rows[2];
  EXPECT_EQ(read(dir_ / "hardened.controller.toml"),
            read(dir_ / (rows[2].back() == '1' || rows[1].back() == '0' ? "inf" : "30") /
                 "best.controller.toml"));
  EXPECT_NE(r.out.find("harden-anchors: done; the last stage's best: " + dir_.string() +
                       "/inf/best.controller.toml"),
            std::string::npos)
      << r.out;
  // Again: every stage is done, nothing is evolved or scored twice.
  expect_again_evolves_nothing(args, dir_ / "inf");
  EXPECT_EQ(split(read(dir_ / "stages.csv"), '\n').size(), 3u);
}

TEST_F(HardenAnchorsScript, AStageThatLosesTheWalkIsRetriedFromHalfWayAfterTheLastThatWalked) {
  // A walker on anchors of 80 N that falls on firm ones (evolution/pilots/README.md), in pools a
  // hair's breadth around it: the firm stage loses the walk, so a stage at twice 80 N starts from
  // the 80 N stage's best, and then the firm stage again from that one's (the one retry used).
  const fs::path out = dir_ / "run";
  const auto r = harden(from_walker(out, {"--forces", "80 inf", "--retries", "1"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows = split(read(out / "stages.csv"), '\n');
  ASSERT_EQ(rows.size(), 5u) << read(out / "stages.csv");
  EXPECT_EQ(rows[1].rfind("80,80,1,", 0), 0u) << rows[1];
  ASSERT_EQ(rows[1].back(), '1') << "the 80 N stage walks: " << rows[1];
  EXPECT_EQ(rows[2].rfind("inf,inf,1,", 0), 0u) << rows[2];
  ASSERT_EQ(rows[2].back(), '0') << "the firm stage falls: " << rows[2];
  EXPECT_EQ(rows[3].rfind("160,160,1,", 0), 0u) << rows[3];
  EXPECT_EQ(rows[4].rfind("inf-try2,inf,1,", 0), 0u) << rows[4];
  EXPECT_NE(read(out / "160.config.toml").find("start_from = \"80/best.controller.toml\""),
            std::string::npos);
  EXPECT_NE(read(out / "160.config.toml").find("anchor_max_force = 160.0"), std::string::npos);
  EXPECT_NE(read(out / "inf-try2.config.toml").find("start_from = \"160/best.controller.toml\""),
            std::string::npos);
  // A second try has a seed of its own (its start may be the first try's, bit for bit).
  EXPECT_NE(read(out / "inf" / "config.toml").find("\nseed = 1\n"), std::string::npos);
  EXPECT_NE(read(out / "inf-try2" / "config.toml").find("\nseed = 1001\n"), std::string::npos);
  // What to go on from: the best of the last stage that walked.
  const std::string kept = rows[4].back() == '1'   ? "inf-try2"
                           : rows[3].back() == '1' ? "160"
                                                   : "80";
  EXPECT_EQ(read(out / "hardened.controller.toml"), read(out / kept / "best.controller.toml"));
  EXPECT_NE(r.out.find("hardened.controller.toml is stage " + kept + "'s best\n"),
            std::string::npos)
      << r.out;
}

TEST_F(HardenAnchorsScript, GivingUpAStageThatLosesTheWalkEndsTheLadderAsStuck) {
  // The walker of the test above, with no retries and --give-up: the firm stage falls, and the
  // ladder ends there; the 80 N stage's best is what it leaves.
  const fs::path out = dir_ / "run";
  const std::vector<std::string> args = from_walker(out, {"--forces", "80 inf 80", "--give-up"});
  const auto r = harden(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows = split(read(out / "stages.csv"), '\n');
  ASSERT_EQ(rows.size(), 3u) << read(out / "stages.csv");
  ASSERT_EQ(rows[1].back(), '1') << "the 80 N stage walks: " << rows[1];
  EXPECT_EQ(rows[2].rfind("inf,inf,1,", 0), 0u) << rows[2];
  ASSERT_EQ(rows[2].back(), '0') << "the firm stage falls: " << rows[2];
  EXPECT_FALSE(fs::exists(out / "80-try2"));  // the stage after the stuck one is not run
  EXPECT_EQ(read(out / "stuck"), "inf\n");
  EXPECT_EQ(read(out / "hardened.controller.toml"), read(out / "80" / "best.controller.toml"));
  EXPECT_NE(r.out.find("harden-anchors: stuck at stage inf, its retries spent; the last stage's "
                       "best: " +
                       (out / "inf" / "best.controller.toml").string() +
                       "; hardened.controller.toml is stage 80's best\n"),
            std::string::npos)
      << r.out;
  // Again: the same ending, nothing evolved.
  expect_again_evolves_nothing(args, out / "inf");
  EXPECT_EQ(read(out / "stuck"), "inf\n");
}

TEST_F(HardenAnchorsScript, BadArgumentsAreOneLineAndExit2) {
  auto r = harden({"--out", dir_.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "harden-anchors: --start FILE and --out DIR are required (see --help)\n");
  r = harden({"--start", "/nonexistent.toml", "--out", dir_.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "harden-anchors: --start: no such file '/nonexistent.toml'\n");
  const std::string start =
      std::string(GAITLAB_SOURCE_DIR) + "/evolution/pilots/box2d-bullet-walker.controller.toml";
  r = harden({"--start", start, "--out", dir_.string(), "--forces", "30 lots"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "harden-anchors: --forces: 'lots' is not a number of newtons or inf\n");
  r = harden({"--start", start, "--out", dir_.string(), "--retries", "-1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "harden-anchors: --retries wants a whole number from 0 to 999, not '-1'\n");
  EXPECT_FALSE(fs::exists(dir_ / "stages.csv"));
}

// scripts/transfer-table: each engine's run replayed on every engine, one table. The table is
// checked from made-up scores (--table-only), so that every cell can be known.
class TransferTableScript : public CampaignScript {
 protected:
  testing::ProgramResult transfer(std::vector<std::string> extra) const {
    std::vector<std::string> argv = {"/bin/bash", kTransfer, "--build",
                                     kBuild,      "--out",   dir_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_program(argv);
  }
  static inline const std::string kTransfer =
      std::string(GAITLAB_SOURCE_DIR) + "/scripts/transfer-table";
};

TEST_F(TransferTableScript, EveryRunReplayedOnEveryEngineWithFreeFeet) {
  const std::vector<std::string>& names = backend_names();
  // Evolved on engine i, replayed on engine j with free feet: 10 (i + 1) + j metres, 30
  // changes, 40 s head high, a slip of 1/32 of the distance (a walker), except on the diagonal:
  // a quarter, no walker (shares exact in binary, so that jq prints them as written). The
  // anchored rows, which the table leaves out, walk nowhere.
  const int n = static_cast<int>(names.size());
  for (int i = 0; i < n; ++i) {
    nlohmann::json score = nlohmann::json::array();
    for (int j = 0; j < n; ++j) {
      for (bool anchored : {false, true}) {
        const double metres = anchored ? 0.0 : 10.0 * (i + 1) + j;
        const double slip = metres / (i == j ? 4.0 : 32.0);
        score.push_back({{"backend", names[static_cast<std::size_t>(j)]},
                         {"anchoring", anchored},
                         {"distance_m", metres},
                         {"foot_changes", 30},
                         {"head_high_s", 40.0},
                         {"foot_slip_m", slip},
                         {"failed", false}});
      }
    }
    const fs::path run = dir_ / names[static_cast<std::size_t>(i)] / "paper" / "seed-1";
    fs::create_directories(run);
    std::ofstream(run / "score.json") << score.dump();
  }
  const auto r = transfer({"--variant", "paper", "--table-only"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> csv = split(read(dir_ / "transfer.csv"), '\n');
  ASSERT_EQ(csv.size(), 1 + names.size() * names.size());
  EXPECT_EQ(csv[0],
            "evolved_on,replayed_on,distance_m,foot_changes,head_high_s,foot_slip_m,walker");
  EXPECT_EQ(csv[1], names[0] + "," + names[0] + ",10,30,40,2.5,0");
  EXPECT_EQ(csv[2], names[0] + "," + names[1] + ",11,30,40,0.34375,1");
  const std::string md = read(dir_ / "transfer.md");
  std::ostringstream row;  // the second engine's row
  row << "| " << names[1] << " |";
  for (int j = 0; j < n; ++j)
    row << " " << 20 + j << ".0 / 30 / 40.0 / " << (j == 1 ? "25%" : "3% *") << " |";
  row << "\n";
  EXPECT_NE(md.find(row.str()), std::string::npos) << md;
  EXPECT_EQ(r.out, md);
}

TEST_F(TransferTableScript, BadArgumentsAndMissingRunsAreOneLine) {
  auto r = transfer({"--variant", "bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "transfer-table: unknown variant 'bogus' (no evolution/configs/bogus.toml)\n");
  r = transfer({"--bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "transfer-table: unknown argument '--bogus' (see --help)\n");
  r = transfer({"--variant", "paper", "--table-only"});
  EXPECT_EQ(r.exit_code, 1);
  const fs::path missing = dir_ / backend_names().front() / "paper" / "seed-1" / "score.json";
  EXPECT_EQ(r.err, "transfer-table: " + missing.string() + ": no score of the run evolved on " +
                       backend_names().front() + "\n");
  EXPECT_FALSE(fs::exists(dir_ / "transfer.csv"));
}

// scripts/evolve-until-walker and scripts/ship-walkers: a run evolved on generation by
// generation until its best walks everywhere, and the walkers shipped with their scores.
class WalkerScripts : public CampaignScript {
 protected:
  testing::ProgramResult script(const std::string& name, std::vector<std::string> extra) const {
    std::vector<std::string> argv = {
        "/bin/bash", std::string(GAITLAB_SOURCE_DIR) + "/scripts/" + name, "--build", kBuild};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_program(argv);
  }
  static inline const std::string kShipped =
      std::string(GAITLAB_SOURCE_DIR) + "/robots/controllers/humanoid/walker-1.controller.toml";
  static inline const std::string kNoWalker =
      std::string(GAITLAB_SOURCE_DIR) + "/evolution/pilots/seed2-box2d-walker.controller.toml";
};

TEST_F(WalkerScripts, AWalkerIsKeptWithItsRecipeAndNotEvolvedAgain) {
  // A pool a hair's breadth around a shipped walker: generation 0's best walks everywhere.
  const fs::path out = dir_ / "run";
  const std::vector<std::string> args = {
      "--start", kShipped, "--config",  tiny_config().string(), "--generations", "3", "--threads",
      "1",       "--out",  out.string()};
  const auto r = script("evolve-until-walker", args);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("evolve-until-walker: a walker, generation 0's best controller: " +
                       out.string() + "/walker.controller.toml"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(read(out / "walker.controller.toml"), read(out / "run" / "best.controller.toml"));
  const std::vector<std::string> checks = split(read(out / "checks.csv"), '\n');
  ASSERT_EQ(checks.size(), 2u);  // the header and generation 0's best (its median not needed)
  EXPECT_EQ(checks[1].rfind("0,best,", 0), 0u);
  EXPECT_EQ(split(checks[1], ',')[3], "1") << checks[1];
  EXPECT_EQ(split(checks[1], ',').size(), 4 + 8 * backend_names().size());
  const std::string recipe = read(out / "recipe.txt");
  EXPECT_EQ(recipe.rfind("scripts/evolve-until-walker --build", 0), 0u) << recipe;
  EXPECT_NE(recipe.find("# the walker: generation 0's best controller of the run\n"),
            std::string::npos)
      << recipe;
  // Again: the walker is there, nothing is evolved.
  const std::string log = read(out / "run" / "log.csv");
  const auto again = script("evolve-until-walker", args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, "evolve-until-walker: " + out.string() + " already has its walker: " +
                           out.string() + "/walker.controller.toml\n");
  EXPECT_EQ(read(out / "run" / "log.csv"), log);

  // Shipped: the walker itself, and a README with its recipe and a row per engine; a second seed
  // checked for one generation without a walker is said so, and an earlier shipping's walker of
  // it is gone.
  fs::create_directories(dir_ / "walkers" / "seed-2");
  fs::rename(out, dir_ / "walkers" / "seed-1");
  std::ofstream(dir_ / "walkers" / "seed-2" / "checks.csv") << "header\n0,best,1,0\n0,median,1,0\n";
  const fs::path dest = dir_ / "dest";
  fs::create_directories(dest);
  std::ofstream(dest / "walker-2.controller.toml") << "an earlier walker\n";
  const auto ship = script("ship-walkers",
                           {(dir_ / "walkers").string(), "--seeds", "2", "--dest", dest.string()});
  ASSERT_EQ(ship.exit_code, 0) << ship.err;
  EXPECT_EQ(read(dest / "walker-1.controller.toml"),
            read(dir_ / "walkers" / "seed-1" / "walker.controller.toml"));
  EXPECT_FALSE(fs::exists(dest / "walker-2.controller.toml"));
  const std::string readme = read(dest / "README.md");
  EXPECT_NE(readme.find(recipe), std::string::npos) << readme;
  EXPECT_NE(readme.find(":\n1 of 2 seeds found one."), std::string::npos) << readme;
  EXPECT_NE(
      readme.find(
          "## seed 2: no walker\n\nNo best or median controller of its first 1 generations was a "
          "walker everywhere\n"),
      std::string::npos)
      << readme;
  // The summary row: a walker on every engine with free feet and on Box2D anchored too (the
  // home engine), its cells in the registry's order, free then anchored.
  const std::size_t at = readme.find("\n| walker-1 |");
  ASSERT_NE(at, std::string::npos) << readme;
  const std::vector<std::string> cells =
      split(readme.substr(at + 1, readme.find('\n', at + 1) - at - 1), '|');
  ASSERT_EQ(cells.size(), 2 + 2 * backend_names().size()) << readme;
  for (std::size_t k = 0; k < backend_names().size(); ++k) {
    EXPECT_EQ(cells[2 + 2 * k], " walks ") << backend_names()[k];
    if (backend_names()[k] == "box2d") {
      EXPECT_EQ(cells[3 + 2 * k], " walks ");
    }
  }
  for (const std::string& b : backend_names()) {
    EXPECT_NE(readme.find("\n| " + b + " | "), std::string::npos) << b << "\n" << readme;
  }
}

TEST_F(WalkerScripts, NoWalkerInTheGenerationsGivenIsExit1WithEachCheckKept) {
  const fs::path out = dir_ / "run";
  const auto r = script("evolve-until-walker",
                        {"--start", kNoWalker, "--config", tiny_config().string(), "--generations",
                         "1", "--threads", "1", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "evolve-until-walker: no walker in 1 generations (checks.csv has each one's scores)\n");
  // Generation 0's best, then its median, each scored and neither a walker.
  const std::vector<std::string> checks = split(read(out / "checks.csv"), '\n');
  ASSERT_EQ(checks.size(), 3u);
  EXPECT_EQ(checks[1].rfind("0,best,", 0), 0u);
  EXPECT_EQ(checks[2].rfind("0,median,", 0), 0u);
  EXPECT_EQ(split(checks[2], ',')[3], "0") << checks[2];
  EXPECT_TRUE(fs::exists(out / "score-0-best.json"));
  EXPECT_TRUE(fs::exists(out / "score-0-median.json"));
  EXPECT_FALSE(fs::exists(out / "walker.controller.toml"));
  // Nothing is shipped when no seed has a walker, and a seed not started is an error.
  const fs::path dest = dir_ / "dest";
  fs::create_directories(dir_ / "walkers");
  fs::rename(out, dir_ / "walkers" / "seed-1");
  auto ship = script("ship-walkers",
                     {(dir_ / "walkers").string(), "--seeds", "1", "--dest", dest.string()});
  EXPECT_EQ(ship.exit_code, 1);
  EXPECT_EQ(ship.err, "ship-walkers: " + (dir_ / "walkers").string() +
                          ": no seed has a walker yet; nothing shipped\n");
  ship = script("ship-walkers",
                {(dir_ / "walkers").string(), "--seeds", "2", "--dest", dest.string()});
  EXPECT_EQ(ship.exit_code, 1);
  EXPECT_EQ(ship.err, "ship-walkers: " + (dir_ / "walkers" / "seed-2").string() +
                          ": not started (scripts/evolve-until-walker makes it)\n");
  EXPECT_FALSE(fs::exists(dest));
}

TEST_F(WalkerScripts, ARecipesWalkersAreShippedFromItsLastStageWithItsReasonsForTheRest) {
  // A folder as scripts/recipe lays it out: seed 1's slip stage found a walker (here a hair's
  // breadth around a shipped one), seed 2 had no gait, seed 3 is under way.
  const fs::path from = dir_ / "recipe";
  const auto r = script("evolve-until-walker",
                        {"--start", kShipped, "--config", tiny_config().string(), "--generations",
                         "1", "--threads", "1", "--out", (from / "seed-1" / "4-slip").string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  fs::create_directories(from / "seed-1" / "1-robust");
  std::ofstream(from / "seed-1" / "1-robust" / "gait-attempt") << "2\n";
  std::ofstream(from / "recipe.csv") << "seed,gait_attempt,walker,found,hours\n"
                                        "1,2,yes,generation 0 best,0.1\n"
                                        "2,,no gait in 5 attempts,,0.9\n"
                                        "3,,under way,,0.2\n";
  std::ofstream(from / "recipe.md")
      << "The walkers' recipe from nothing (scripts/recipe --generations \"300 60 30 60\" "
         "--attempts 5): 1 of 3 seeds end in a walker.\n";
  const fs::path dest = dir_ / "dest";
  auto ship = script("ship-walkers", {from.string(), "--seeds", "3", "--dest", dest.string()});
  EXPECT_EQ(ship.exit_code, 1);
  EXPECT_EQ(ship.err, "ship-walkers: " + (from / "seed-3").string() +
                          ": under way (scripts/recipe makes it)\n");
  EXPECT_FALSE(fs::exists(dest));

  ship = script("ship-walkers", {from.string(), "--seeds", "2", "--dest", dest.string()});
  ASSERT_EQ(ship.exit_code, 0) << ship.err;
  EXPECT_EQ(read(dest / "walker-1.controller.toml"),
            read(from / "seed-1" / "4-slip" / "walker.controller.toml"));
  const std::string readme = read(dest / "README.md");
  EXPECT_NE(readme.find("Made by seed 1 of `scripts/recipe --generations \"300 60 30 60\" "
                        "--attempts 5`\n(stage 1's gait at attempt 2), whose last stage was:\n\n"
                        "```sh\n" +
                        read(from / "seed-1" / "4-slip" / "recipe.txt")),
            std::string::npos)
      << readme;
  EXPECT_NE(readme.find("## seed 2: no walker\n\nIts first stage found no gait in 5 attempts (" +
                        (from / "seed-2" / "1-robust").string() + ").\n"),
            std::string::npos)
      << readme;
}

TEST_F(WalkerScripts, BadArgumentsAreOneLineAndExit2) {
  auto r = script("evolve-until-walker", {"--out", dir_.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      r.err,
      "evolve-until-walker: --start FILE, --config FILE and --out DIR are required (see --help)\n");
  r = script("evolve-until-walker",
             {"--start", "/nonexistent.toml", "--config", kNoWalker, "--out", dir_.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "evolve-until-walker: --start: no such file '/nonexistent.toml'\n");
  r = script("evolve-until-walker", {"--start", kNoWalker, "--config", kNoWalker, "--out",
                                     dir_.string(), "--generations", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "evolve-until-walker: --generations wants a whole number >= 1, not '0'\n");
  r = script("ship-walkers", {});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "ship-walkers: which DIR? (see --help)\n");
  r = script("ship-walkers", {"a", "b"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "ship-walkers: one DIR, not 'a' and 'b'\n");
  EXPECT_TRUE(fs::is_empty(dir_));
}

// scripts/recipe: the walkers' whole chain from nothing, seed by seed; here its first stage's
// attempts (the later stages are the scripts tested above) and its table.
class RecipeScript : public CampaignScript {
 protected:
  testing::ProgramResult recipe(std::vector<std::string> extra) const {
    std::vector<std::string> argv = {
        "/bin/bash", std::string(GAITLAB_SOURCE_DIR) + "/scripts/recipe",
        "--build",   kBuild,
        "--out",     (dir_ / "recipe").string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_program(argv);
  }
};

TEST_F(RecipeScript, AnAttemptWithoutAGaitIsFollowedByAFreshOneUntilTheLast) {
  // One generation of stage 1 finds no gait: each attempt runs from nothing with its own seed,
  // and after the last one the seed ends without the later stages.
  const std::vector<std::string> args = {"--seeds",    "2", "--from-seed",   "2",
                                         "--attempts", "2", "--generations", "1 1 1 1",
                                         "--threads",  "1"};
  const auto r = recipe(args);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path seed = dir_ / "recipe" / "seed-2";
  EXPECT_NE(read(seed / "1-robust" / "attempt-1" / "config.toml").find("\nseed = 2\n"),
            std::string::npos);
  EXPECT_NE(read(seed / "1-robust" / "attempt-2" / "config.toml").find("\nseed = 1002\n"),
            std::string::npos);
  for (const char* attempt : {"attempt-1", "attempt-2"}) {
    EXPECT_EQ(read(seed / "1-robust" / attempt / "gait.txt"), "none\n") << attempt;
  }
  EXPECT_FALSE(fs::exists(seed / "1-robust" / "gait-attempt"));
  EXPECT_FALSE(fs::exists(seed / "2-two-engines"));
  EXPECT_FALSE(fs::exists(dir_ / "recipe" / "seed-1"));
  EXPECT_NE(r.out.find("recipe: seed 2: no gait in 2 attempts of stage 1\n"), std::string::npos)
      << r.out;
  const std::vector<std::string> rows = split(read(dir_ / "recipe" / "recipe.csv"), '\n');
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], "seed,gait_attempt,walker,found,hours");
  EXPECT_EQ(rows[1], "1,,not run yet,,");
  EXPECT_EQ(rows[2], "2,,no gait in 2 attempts,,0.0");  // seconds, not hours, of evolving

  // Again: the seed is done, nothing is evolved, the table is the same.
  const std::string log = read(seed / "1-robust" / "attempt-2" / "log.csv");
  const auto again = recipe(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out.find("recipe: seed"), std::string::npos) << again.out;
  EXPECT_EQ(read(seed / "1-robust" / "attempt-2" / "log.csv"), log);
  EXPECT_NE(
      read(dir_ / "recipe" / "recipe.md").find("\n| 2 |  | no gait in 2 attempts |  | 0.0 |\n"),
      std::string::npos);
}

TEST_F(RecipeScript, AStuckStageThreeIsTriedAgainFromStageTwoWithASeedOfItsOwnUntilTheLast) {
  // Stage 1's one attempt of one generation, taken for a gait (a controller that falls, so that
  // the stages from it are quick), and stage 3 stuck in both tries (as harden-anchors --give-up
  // leaves it): stage 2 runs once a try, each with its own seed, and the seed ends there.
  std::vector<std::string> args = {"--seeds",   "2", "--from-seed",   "2",      "--attempts", "1",
                                   "--threads", "1", "--generations", "1 1 1 1"};
  ASSERT_EQ(recipe(args).exit_code, 0);
  const fs::path seed = dir_ / "recipe" / "seed-2";
  std::ofstream(seed / "1-robust" / "gait-attempt") << "1\n";
  for (const char* stage : {"3-anchors", "3-anchors-try2"}) {
    fs::create_directories(seed / stage);
    std::ofstream(seed / stage / "stuck") << "134\n";
  }
  args.insert(args.end(), {"--tries", "2"});
  const auto r = recipe(args);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(read(seed / "2-start.controller.toml"),
            read(seed / "1-robust" / "attempt-1" / "best.controller.toml"));
  EXPECT_NE(read(seed / "2-two-engines" / "config.toml").find("\nseed = 2\n"), std::string::npos);
  EXPECT_NE(read(seed / "2-two-engines-try2" / "config.toml").find("\nseed = 1002\n"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(seed / "2-two-engines-try3"));
  EXPECT_FALSE(fs::exists(seed / "4-slip"));
  EXPECT_NE(r.out.find("recipe: seed 2: stuck in stage 3 in 2 tries\n"), std::string::npos)
      << r.out;
  const std::vector<std::string> rows = split(read(dir_ / "recipe" / "recipe.csv"), '\n');
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2], "2,1,stuck in stage 3 in 2 tries,,0.0");

  // Again: the seed is done, nothing is evolved.
  const std::string log = read(seed / "2-two-engines-try2" / "log.csv");
  const auto again = recipe(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out.find("recipe: seed"), std::string::npos) << again.out;
  EXPECT_EQ(read(seed / "2-two-engines-try2" / "log.csv"), log);
}

TEST_F(RecipeScript, TheGaitIsTheWalkerCheckWithoutTheSlide) {
  // evaluate's rows: a walk that slides half its distance, one that does not, one step short.
  const fs::path rows = dir_ / "rows.json";
  std::ofstream(rows) << R"([
    {"foot_changes": 30, "distance_m": 12, "head_high_s": 40, "foot_slip_m": 6, "failed": false},
    {"foot_changes": 30, "distance_m": 12, "head_high_s": 40, "foot_slip_m": 0.5, "failed": false},
    {"foot_changes": 19, "distance_m": 12, "head_high_s": 40, "foot_slip_m": 0.5, "failed": false}
  ])";
  const auto r =
      run_program({"/usr/bin/jq", "-c", "-L", std::string(GAITLAB_SOURCE_DIR) + "/scripts/lib",
                   "include \"walker\"; [.[] | [gait, walker]]", rows.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "[[true,false],[true,true],[false,false]]\n");
}

TEST_F(RecipeScript, ACampaignRunsTheRecipeSeedBySeedAndScoresItsFurthestStage) {
  // The recipe as a campaign variant (Box2D its home engine): one generation a stage finds no
  // gait in any of the 3 attempts; the seed is scored at the last attempt's best, its
  // generations those of all 3.
  const auto r = run_program({"/bin/bash", kCampaign, "--build", kBuild, "--out", dir_.string(),
                              "--seeds", "1", "--variants", "recipe", "--recipe-generations",
                              "1 1 1 1", "--recipe-attempts", "3", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path seed = dir_ / "recipe" / "seed-1";
  EXPECT_EQ(split(read(dir_ / "recipe" / "recipe.csv"), '\n').back(),
            "1,,no gait in 3 attempts,,0.0");
  EXPECT_NE(r.out.find("campaign: scoring " + seed.string() +
                       " (1-robust/attempt-3/best.controller.toml)\n"),
            std::string::npos)
      << r.out;
  const nlohmann::json score = nlohmann::json::parse(read(seed / "score.json"));
  EXPECT_EQ(score.size(), 2 * backend_names().size());
  const std::vector<std::string> lines = split(read(dir_ / "summary.csv"), '\n');
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> row = split(lines[1], ',');
  ASSERT_EQ(row.size(), 5 + 10 * backend_names().size()) << lines[1];
  EXPECT_EQ(row[0], "recipe");
  EXPECT_EQ(row[2], "3");
  EXPECT_EQ(row[3],
            split(split(read(seed / "1-robust" / "attempt-3" / "log.csv"), '\n').back(), ',')[2]);
}

TEST_F(RecipeScript, TheFurthestStageOfASeedIsItsWalkerOrItsLatestBest) {
  // scripts/lib/recipe.sh on a seed's folder as it fills, stage by stage, under the scripts' set
  // -e (a missing stage is no error).
  const fs::path seed = dir_ / "seed-1";
  const auto latest = [&] {
    const auto r =
        run_program({"/bin/bash", "-c",
                     "source " + std::string(GAITLAB_SOURCE_DIR) +
                         "/scripts/lib/recipe.sh && set -euo pipefail && recipe_latest \"$0\"",
                     seed.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  const auto touch = [&](const fs::path& file, const std::string& text = "") {
    fs::create_directories((seed / file).parent_path());
    std::ofstream(seed / file) << text;
  };
  const auto at = [&](const std::string& run, const std::string& controller) {
    return (seed / run).string() + "\n" + (seed / controller).string() + "\n";
  };
  EXPECT_EQ(latest(), "");
  touch("1-robust/attempt-2/best.controller.toml");
  touch("1-robust/attempt-10/best.controller.toml");  // by number, not by name
  EXPECT_EQ(latest(), at("1-robust/attempt-10", "1-robust/attempt-10/best.controller.toml"));
  touch("2-two-engines/best.controller.toml");
  EXPECT_EQ(latest(), at("2-two-engines", "2-two-engines/best.controller.toml"));
  touch("3-anchors/stages.csv", "stage,force_n\n");  // no stage finished yet
  touch("3-anchors/80/best.controller.toml");
  EXPECT_EQ(latest(), at("2-two-engines", "2-two-engines/best.controller.toml"));
  touch("3-anchors/stages.csv", "stage,force_n\n80,80\n120,120\n100,100\n");
  touch("3-anchors/120/best.controller.toml");
  touch("3-anchors/100/best.controller.toml");
  EXPECT_EQ(latest(), at("3-anchors/100", "3-anchors/100/best.controller.toml"));
  // Stage 3 stuck: stages 2 and 3 again, in a second try's folders.
  fs::create_directories(seed / "2-two-engines-try2");  // under way, no best yet
  EXPECT_EQ(latest(), at("3-anchors/100", "3-anchors/100/best.controller.toml"));
  touch("2-two-engines-try2/best.controller.toml");
  EXPECT_EQ(latest(), at("2-two-engines-try2", "2-two-engines-try2/best.controller.toml"));
  touch("3-anchors-try2/stages.csv", "stage,force_n\n80,80\n");
  touch("3-anchors-try2/80/best.controller.toml");
  EXPECT_EQ(latest(), at("3-anchors-try2/80", "3-anchors-try2/80/best.controller.toml"));
  touch("4-slip/run/best.controller.toml");
  EXPECT_EQ(latest(), at("4-slip/run", "4-slip/run/best.controller.toml"));
  touch("4-slip/walker.controller.toml");
  EXPECT_EQ(latest(), at("4-slip/run", "4-slip/walker.controller.toml"));
}

TEST_F(RecipeScript, BadArgumentsAreOneLineAndExit2) {
  auto r = recipe({"--seeds", "2", "--from-seed", "3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "recipe: --from-seed 3 is past --seeds 2\n");
  r = recipe({"--attempts", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "recipe: --attempts wants a whole number from 1 to 999999, not '0'\n");
  r = recipe({"--tries", "x"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "recipe: --tries wants a whole number from 1 to 999999, not 'x'\n");
  r = recipe({"--generations", "300 60 30"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "recipe: --generations wants four whole numbers >= 1, not '300 60 30'\n");
  r = recipe({"--walkers"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "recipe: unknown argument '--walkers' (see --help)\n");
  EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
}  // namespace gaitlab
