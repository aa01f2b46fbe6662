// scripts/campaign, run as a user runs it: one seed of one generation of the paper's evolution,
// scored and replayed on every engine, summarised; its progress report; its errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::run_program;

const std::string kCampaign = std::string(GAITLAB_SOURCE_DIR) + "/scripts/campaign";
const std::string kBuild = GAITLAB_BUILD_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string field; std::getline(s, field, sep);) out.push_back(field);
  return out;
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
    std::vector<std::string> argv = {"/bin/bash", kCampaign, "--build",
                                     kBuild,      "--out",   dir_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_program(argv);
  }
  fs::path dir_;
};

TEST_F(CampaignScript, OneGenerationIsScoredReplayedAndSummarised) {
  const auto r = campaign({"--seeds", "1", "--generations", "1", "--variants", "plain"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path run = dir_ / "plain" / "seed-1";
  for (const char* f : {"log.csv", "best.controller.toml", "score.json", "transfer.json"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
  // The replay covers every engine, anchoring off and on.
  const std::string transfer = read(run / "transfer.json");
  for (const char* b : {"box2d", "ode", "bullet"}) {
    for (const char* a : {"false", "true"}) {
      EXPECT_NE(transfer.find(std::string("\"backend\": \"") + b +
                              "\", \"scenario\": \"gait\", \"anchoring\": " + a),
                std::string::npos)
          << b << " " << a;
    }
  }
  const std::vector<std::string> lines = split(read(dir_ / "summary.csv"), '\n');
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "variant,seed,generations,best_fitness,upright_s,head_high_s,distance_m,foot_changes,"
            "steps,slip_m,anchored_distance_m,ode_distance_m,bullet_distance_m");
  const std::vector<std::string> row = split(lines[1], ',');
  ASSERT_EQ(row.size(), 13u) << lines[1];
  EXPECT_EQ(row[0], "plain");
  EXPECT_EQ(row[1], "1");
  EXPECT_EQ(row[2], "1");  // generations done
  // The stand stage's best fitness is the best genome's seconds upright, which evaluate
  // measures again in the same episode.
  EXPECT_NEAR(std::stod(row[3]), std::stod(row[4]), 1e-9) << lines[1];
  for (std::size_t i = 3; i < row.size(); ++i) EXPECT_FALSE(row[i].empty()) << i;
  const std::string md = read(dir_ / "summary.md");
  EXPECT_NE(md.find("| variant | runs | stand 40 s |"), std::string::npos) << md;
  EXPECT_NE(md.find("| plain | 1 | 1 |"), std::string::npos) << md;
  EXPECT_NE(r.out.find("campaign: results in " + dir_.string()), std::string::npos) << r.out;
}

TEST_F(CampaignScript, ScoreOnlySkipsRunsNotStartedAndEvolvesNothing) {
  const auto r = campaign({"--seeds", "1", "--variants", "mirrored", "--score-only"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mirrored/seed-1: not started"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "mirrored" / "seed-1"));
  EXPECT_EQ(split(read(dir_ / "summary.csv"), '\n').size(), 1u);  // the header only
}

TEST_F(CampaignScript, BadArgumentsAreOneLineAndExit2) {
  auto r = campaign({"--variants", "bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "campaign: unknown variant 'bogus'\n");
  r = campaign({"--bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "campaign: unknown argument '--bogus' (see --help)\n");
}

}  // namespace
}  // namespace gaitlab
