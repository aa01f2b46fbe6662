// The learn config: documented defaults, strict parsing, the resolved round trip.
#include "learning/config.h"

#include <gtest/gtest.h>

#include "learning/error.h"

namespace gaitlab {
namespace {

std::string error_of(std::string_view text) {
  try {
    parse_learn_config(text, "learn.toml");
  } catch (const LearnError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LearnConfig, DefaultsAreThePapersWithMnihsFixes) {
  const LearnConfig c = parse_learn_config("", "empty.toml");
  EXPECT_EQ(c.method, Method::kQNet);
  EXPECT_TRUE(c.evaluate);
  EXPECT_EQ(c.policy.hidden, std::vector<int>{74});
  EXPECT_EQ(c.policy.features, FeatureSet::kSeed26);
  EXPECT_TRUE(c.learner.replay);
  EXPECT_TRUE(c.learner.target_network);
  EXPECT_EQ(c.learner.td_clip, 1.0);
  EXPECT_EQ(c.policy.action.stiffness, 0.5);
  EXPECT_EQ(c.reward.fall_penalty, 1.0);
  EXPECT_EQ(c.episode.seconds, 40.0);
  EXPECT_TRUE(c.physics.empty());
}

TEST(LearnConfig, ReadsEveryTable) {
  const LearnConfig c = parse_learn_config(R"(
seed = 5
episodes = 40
batch = 4
threads = 2
evaluate = false
method = "qnet"
[qnet]
hidden = [16, 8]
activation = "sigmoid"
gamma = 0.9
optimizer = "sgd"
learning_rate = 0.01
td_clip = 0
replay = false
target_network = false
target_period = 7
ascent_restarts = 2
ascent_steps = 3
ascent_rate = 0.5
exploration_sigma = 0.2
stiffness = 0.75
[reward]
fall_penalty = 2
end_on_fall = false
[episode]
seconds = 5
[physics]
substeps = 4
)",
                                           "learn.toml");
  EXPECT_EQ(c.seed, 5u);
  EXPECT_EQ(c.episodes, 40);
  EXPECT_EQ(c.batch, 4);
  EXPECT_EQ(c.threads, 2);
  EXPECT_FALSE(c.evaluate);
  EXPECT_EQ(c.policy.hidden, (std::vector<int>{16, 8}));
  EXPECT_EQ(c.policy.activation, Activation::kSigmoid);
  EXPECT_EQ(c.learner.step.rule, StepRule::kSgd);
  EXPECT_EQ(c.learner.step.learning_rate, 0.01);
  EXPECT_FALSE(c.learner.replay);
  EXPECT_FALSE(c.learner.target_network);
  EXPECT_EQ(c.learner.target_period, 7);
  EXPECT_EQ(c.policy.ascent.restarts, 2);
  EXPECT_EQ(c.policy.ascent.steps, 3);
  EXPECT_EQ(c.policy.ascent.rate, 0.5);
  EXPECT_EQ(c.policy.action.stiffness, 0.75);
  EXPECT_EQ(c.reward.fall_penalty, 2.0);
  EXPECT_FALSE(c.reward.end_on_fall);
  EXPECT_EQ(c.episode.seconds, 5.0);
  ASSERT_EQ(c.physics.size(), 1u);
  EXPECT_EQ(c.physics[0].key, "substeps");
}

// A qtree config: its table in the resolved config, not [qnet]'s; read back the same.
TEST(LearnConfig, AQTreeConfigRoundTrips) {
  const LearnConfig c = parse_learn_config(
      "method = \"qtree\"\n[qtree]\nlearner = \"fitted-q\"\ntrees = 7\naction_samples = 9\n",
      "learn.toml");
  EXPECT_EQ(c.method, Method::kQTree);
  EXPECT_EQ(c.tree.learner, TreeLearnerKind::kFittedQ);
  EXPECT_EQ(c.tree.boost.trees, 7);
  EXPECT_EQ(c.tree_policy.action_samples, 9);
  const std::string text = to_toml(c);
  EXPECT_NE(text.find("\n[qtree]\nfeatures = \"seed26\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nlearner = \"fitted-q\"\n"), std::string::npos);
  EXPECT_EQ(text.find("[qnet]"), std::string::npos);
  EXPECT_EQ(text.find("max_leaves"), std::string::npos);  // the model tree's, not used
  const LearnConfig back = parse_learn_config(text, "config.toml");
  EXPECT_EQ(to_toml(back), text);
  EXPECT_EQ(config_hash(back), config_hash(c));
}

TEST(LearnConfig, RefusesUnknownKeysAndBadValuesWithTheirPlace) {
  EXPECT_NE(error_of("[qnet]\nreplay_size = 5\n")
                .find("learn.toml:2:1: qnet: replay_size: unknown key; expected one of hidden,"),
            std::string::npos);
  EXPECT_NE(error_of("[qnet]\ngamma = 1.5\n").find("learn.toml:2:9: qnet: gamma:"),
            std::string::npos);
  EXPECT_NE(error_of("[qnet]\nstiffness = -1\n").find("learn.toml:2:13: qnet: stiffness:"),
            std::string::npos);
  EXPECT_NE(error_of("method = \"qtrees\"\n").find("learn.toml:1:10: method:"), std::string::npos);
  // A learner's own keys go with it only.
  EXPECT_NE(error_of("[qtree]\ntrees = 5\n")
                .find("learn.toml:2:9: qtree: trees: only with learner = \"fitted-q\""),
            std::string::npos);
  EXPECT_NE(error_of("[qtree]\nlearner = \"fitted-q\"\nmax_leaves = 5\n")
                .find("learn.toml:3:14: qtree: max_leaves: only with learner = \"model-tree\""),
            std::string::npos);
  EXPECT_NE(error_of("[qtree]\nlearner = \"forest\"\n").find("learn.toml:2:11: qtree: learner:"),
            std::string::npos);
  EXPECT_EQ(error_of("[rewards]\n"),
            "learn.toml:1:2: rewards: unknown key (did you mean 'reward'?)");
  EXPECT_NE(error_of("[qnet]\nreplay_start = 10\nreplay_capacity = 5\n")
                .find("replay_start 10 is more than replay_capacity 5"),
            std::string::npos);
}

TEST(LearnConfig, TheResolvedConfigReadsBackToTheSameValues) {
  LearnConfig c = parse_learn_config("seed = 3\n[qnet]\nhidden = [20]\n[physics]\nsubsteps = 4\n",
                                     "learn.toml");
  resolve_physics(c, RobotDescription{});
  const std::string text = to_toml(c);
  LearnConfig back = parse_learn_config(text, "config.toml");
  resolve_physics(back, RobotDescription{});  // as --resume reads a run folder's config
  EXPECT_EQ(to_toml(back), text);
  EXPECT_EQ(config_hash(back), config_hash(c));
  // episodes and threads do not change the hash (a run may be resumed with more episodes);
  // a learning value does.
  LearnConfig more = c;
  more.episodes += 10;
  more.threads = 2;
  EXPECT_EQ(config_hash(more), config_hash(c));
  more.learner.gamma = 0.5;
  EXPECT_NE(config_hash(more), config_hash(c));
}

// The paper's version: the fixes off, the rest as the defaults but where it says otherwise.
TEST(LearnConfig, ThePapersConfigTurnsTheFixesOff) {
  const LearnConfig c =
      load_learn_config(std::string(GAITLAB_SOURCE_DIR) + "/learning/configs/paper.toml");
  EXPECT_FALSE(c.learner.replay);
  EXPECT_FALSE(c.learner.target_network);
  EXPECT_EQ(c.learner.td_clip, 0.0);
  EXPECT_EQ(c.learner.step.rule, StepRule::kSgd);
  EXPECT_EQ(c.policy, QPolicySpec{});
  EXPECT_EQ(c.episode.seconds, 40.0);
}

}  // namespace
}  // namespace gaitlab
