#include "control/controller_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/control/test_robot.h"
#include "tests/support/expect_error.h"
#include "tests/support/files.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::test_humanoid;

class ControllerFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("gaitlab_control_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path path(const std::string& name) const { return dir_ / name; }

  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
  }

  // A valid controller for test_humanoid with awkward weights.
  static ControllerFile sample(bool mirrored = false, double clock_period = 0.0) {
    const RobotDescription robot = test_humanoid();
    Controller c(robot, ControllerSpec{.mirrored = mirrored, .clock_period = clock_period});
    std::vector<double> w(static_cast<std::size_t>(c.parameter_count()));
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (i % 2 == 0) {
        w[i] = normal(rng);
      } else {  // any finite bit pattern: subnormals, huge and tiny exponents
        double d;
        do {
          const std::uint64_t bits = rng();
          std::memcpy(&d, &bits, sizeof d);
        } while (!std::isfinite(d));
        w[i] = d;
      }
    }
    w[1] = -0.0;
    w[3] = std::numeric_limits<double>::denorm_min();
    w[5] = std::numeric_limits<double>::max();
    w[7] = std::numeric_limits<double>::lowest();
    w[9] = 1.0 / 3.0;
    w[11] = 0.1;
    w[13] = 1.0;
    w[15] = 1e22;
    c.set_parameters(w);
    return make_controller_file(c, robot);
  }

  std::string error_of(const fs::path& p, const RobotDescription& robot) {
    try {
      load_controller(p, robot);
    } catch (const ControllerError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path dir_;
};

void expect_bit_exact(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a[i], &b[i], sizeof(double)), 0)
        << "weight " << i << ": " << a[i] << " came back as " << b[i];
  }
}

TEST_F(ControllerFileTest, RoundTripIsBitExact) {
  for (bool mirrored : {false, true}) {
    const ControllerFile saved = sample(mirrored);
    save_controller(path("c.toml"), saved);
    const ControllerFile loaded = load_controller(path("c.toml"), test_humanoid());
    EXPECT_EQ(loaded.spec, saved.spec);
    EXPECT_EQ(loaded.robot_name, "test_humanoid");
    EXPECT_EQ(loaded.robot_hash, 0x0123456789abcdefULL);
    EXPECT_EQ(loaded.layers, (std::vector<int>{26, 74, 26}));
    expect_bit_exact(saved.weights, loaded.weights);
  }
}

TEST_F(ControllerFileTest, RoundTripWithoutTheOptionalShape) {
  ControllerFile saved = sample();
  saved.layers.clear();  // as a caller that only fills spec, name, hash and weights
  saved.spec.activation = Activation::kTanh;
  save_controller(path("c.toml"), saved);
  EXPECT_EQ(read(path("c.toml")).find("layers ="), std::string::npos);
  const ControllerFile loaded = load_controller(path("c.toml"), test_humanoid());
  EXPECT_EQ(loaded.spec.activation, Activation::kTanh);
  EXPECT_EQ(loaded.layers, (std::vector<int>{26, 74, 26}));
  expect_bit_exact(saved.weights, loaded.weights);
}

TEST_F(ControllerFileTest, LoadedControllerActsLikeTheSavedOne) {
  const RobotDescription robot = test_humanoid();
  const ControllerFile saved = sample(true);
  save_controller(path("c.toml"), saved);
  Controller a = make_controller(saved, robot);
  Controller b = make_controller(load_controller(path("c.toml"), robot), robot);
  State s;
  for (const BodyDesc& body : robot.bodies) s.bodies.push_back({body.position.x, body.position.y});
  s.joints.resize(robot.joints.size());
  std::vector<SpringCommand> sa(13), sb(13);
  a.act(s, sa);
  b.act(s, sb);
  for (int j = 0; j < 13; ++j) {
    EXPECT_EQ(sa[j].stiffness, sb[j].stiffness);
    EXPECT_EQ(sa[j].rest, sb[j].rest);
  }
}

TEST_F(ControllerFileTest, FileIsReadableText) {
  save_controller(path("c.toml"), sample(true));
  const std::string text = read(path("c.toml"));
  for (const char* line :
       {"format = 1\nchecksum = \"fnv1a64:", "[robot]\n", "name = \"test_humanoid\"\n",
        "hash = \"0x0123456789abcdef\"\n", "layers = [26, 74, 26]", "hidden = [74]\n",
        "activation = \"sigmoid\"\n", "features = \"seed26\"\n", "mirrored = true\n",
        "count = 3948\n", "# layer 1: 74 neurons x 26 inputs, one line per neuron\n",
        "# layer 2: 26 biases\n", " -0.0,", " 0.1,", " 1.0,", " 0.3333333333333333,"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line;
  }
}

TEST_F(ControllerFileTest, AClockIsWrittenOnlyWhenTheNetworkHasOne) {
  save_controller(path("plain.toml"), sample(true));
  EXPECT_EQ(read(path("plain.toml")).find("clock_period"), std::string::npos);
  const ControllerFile saved = sample(true, 1.25);
  save_controller(path("clock.toml"), saved);
  EXPECT_NE(read(path("clock.toml")).find("\nclock_period = 1.25  # s\n"), std::string::npos);
  const ControllerFile loaded = load_controller(path("clock.toml"), test_humanoid());
  EXPECT_EQ(loaded.spec.clock_period, 1.25);
  EXPECT_EQ(loaded.layers, (std::vector<int>{28, 74, 26}));
  expect_bit_exact(saved.weights, loaded.weights);
}

TEST_F(ControllerFileTest, SaveReplacesAtomicallyAndLeavesNoTemporary) {
  write(path("c.toml"), "old content");
  save_controller(path("c.toml"), sample());
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"c.toml"});
  EXPECT_NO_THROW(load_controller(path("c.toml"), test_humanoid()));
}

TEST_F(ControllerFileTest, SaveRefusesNonFiniteWeightsAndWritesNothing) {
  ControllerFile file = sample();
  file.weights[17] = std::numeric_limits<double>::quiet_NaN();
  const fs::path p = path("c.toml");
  try {
    save_controller(p, file);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": weight 17 is not finite, refusing to save");
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(ControllerFileTest, SaveIntoAMissingDirectoryNamesTheFile) {
  const fs::path p = path("no/such/dir/c.toml");
  try {
    save_controller(p, sample());
    FAIL();
  } catch (const ControllerError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(p.string() + ": cannot create a temporary file in '", 0), 0u) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

TEST_F(ControllerFileTest, AnotherRobotsControllerIsRefused) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  RobotDescription other = test_humanoid();
  other.name = "wheel";
  other.source = "robots/models/wheel.toml";
  EXPECT_EQ(error_of(p, other), p.string() +
                                    ": made for robot 'test_humanoid', not for robot 'wheel' "
                                    "(robots/models/wheel.toml)");
  RobotDescription changed = test_humanoid();
  changed.hash = 1;
  EXPECT_EQ(error_of(p, changed), p.string() +
                                      ": made for robot 'test_humanoid' with description hash "
                                      "0x0123456789abcdef, but this robot 'test_humanoid' has hash "
                                      "0x0000000000000001 (its description changed)");
}

TEST_F(ControllerFileTest, WrongWeightCountIsRefused) {
  const fs::path p = path("c.toml");
  ControllerFile file = sample();
  file.layers.clear();
  file.weights.pop_back();
  save_controller(p, file);
  EXPECT_EQ(error_of(p, test_humanoid()),
            p.string() + ": 3947 weights, but network [26, 74, 26] has 3948");

  // With the shape given, save itself refuses the mismatch.
  ControllerFile shaped = sample();
  shaped.weights.pop_back();
  try {
    save_controller(p, shaped);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_EQ(std::string(e.what()),
              p.string() + ": 3947 weights for network [26, 74, 26], which has 3948");
  }
}

TEST_F(ControllerFileTest, NetworkOfAnotherShapeIsRefused) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  RobotDescription fewer = test_humanoid();  // same name and hash, a joint less: a forged file
  fewer.joints.pop_back();
  fewer.joints[testing::kAnkleL].mirror = -1;
  EXPECT_EQ(error_of(p, fewer),
            p.string() +
                ": network [26, 74, 26] does not fit robot 'test_humanoid', which needs "
                "[25, 74, 24]");
}

TEST_F(ControllerFileTest, TruncatedFileIsRefused) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  const std::string text = read(p);
  // Mid-array, just before the closing bracket, inside a string.
  for (std::size_t cut : {text.size() / 2, text.size() - 3, text.find("hash = ") + 10}) {
    write(p, text.substr(0, cut));
    const std::string what = error_of(p, test_humanoid());
    EXPECT_TRUE(
        std::regex_match(what, std::regex(std::regex_replace(p.string(), std::regex("[.]"), "[.]") +
                                          ":[0-9]+:[0-9]+: TOML syntax error: [^\n]+")))
        << what;
  }
  // Cut before the weights: a missing key.
  write(p, text.substr(0, text.find("[weights]")));
  EXPECT_EQ(
      error_of(p, test_humanoid()),
      p.string() + ":1:1: weights: missing; expected a [weights] table with count and values");
}

TEST_F(ControllerFileTest, CorruptFileIsRefused) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  std::string text = read(p);
  const std::size_t at = text.find(" 0.1,");
  write(p, text.substr(0, at) + " 0.1.5," + text.substr(at + 5));
  std::string what = error_of(p, test_humanoid());
  EXPECT_EQ(what.rfind(p.string() + ":", 0), 0u) << what;
  EXPECT_NE(what.find("TOML syntax error"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;

  write(p, std::string("\x01\xff\xfe garbage \0 bytes", 20));
  what = error_of(p, test_humanoid());
  EXPECT_NE(what.find("TOML syntax error"), std::string::npos) << what;

  write(p, "format = 1\n[robot]\nname = 3\n");
  EXPECT_EQ(error_of(p, test_humanoid()),
            p.string() + ":3:8: robot: name: expected a string, got an integer");

  text = read(path("c.toml"));
  write(p, "");
  EXPECT_EQ(
      error_of(p, test_humanoid()),
      p.string() + ":1:1: format: missing; expected format = 1 (not a gaitlab controller file?)");
}

TEST_F(ControllerFileTest, EditedValuesAreRefusedWithTheirLine) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  const std::string text = read(p);
  const auto replaced = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.substr(0, at) + to + text.substr(at + from.size());
  };
  write(p, replaced("activation = \"sigmoid\"", "activation = \"relu\""));
  EXPECT_EQ(
      error_of(p, test_humanoid()),
      p.string() +
          ":13:14: network: activation: expected one of \"sigmoid\" or \"tanh\", got \"relu\"");
  write(p, replaced("count = 3948", "count = 3000"));
  const std::string what = error_of(p, test_humanoid());
  EXPECT_NE(
      what.find(": weights: values: holds 3948 numbers but count is 3000 (truncated or edited?)"),
      std::string::npos)
      << what;
  write(p, replaced("hidden = [74]", "hidden = [75]"));
  EXPECT_EQ(error_of(p, test_humanoid()),
            p.string() + ":11:10: network: layers: [26, 74, 26] disagrees with hidden [75]");
}

// Any change after saving is refused by the checksum: of 300 single-bit flips anywhere in the
// file, 104 used to be accepted (a weight's digit, the activation, the mirrored flag).
TEST_F(ControllerFileTest, EverySingleBitFlipIsRefused) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  const std::string text = read(p);
  std::mt19937_64 rng(7);
  for (int flip = 0; flip < 300; ++flip) {
    const std::size_t byte = rng() % text.size();
    const int bit = static_cast<int>(rng() % 8);
    std::string damaged = text;
    damaged[byte] = static_cast<char>(damaged[byte] ^ (1 << bit));
    write(p, damaged);
    EXPECT_NE(error_of(p, test_humanoid()), "(no error)") << "byte " << byte << ", bit " << bit;
  }
}

// A weight changed by hand is refused, naming the checksum's line; with the checksum line
// removed the same file is accepted, with the new weight.
TEST_F(ControllerFileTest, AnEditIsAcceptedOnlyWithoutTheChecksumLine) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  std::string text = read(p);
  const std::size_t at = text.find(" 0.1,");
  text.replace(at, 5, " 0.2,");
  write(p, text);
  EXPECT_EQ(error_of(p, test_humanoid()),
            p.string() +
                ":4:12: checksum: the file does not match its checksum: it changed since it was "
                "saved (to accept a change made on purpose, remove the checksum line)");
  write(p, testing::without_checksum(text));
  const ControllerFile loaded = load_controller(p, test_humanoid());
  EXPECT_EQ(loaded.weights[11], 0.2);
  // Saved again, it has a checksum once more.
  save_controller(p, loaded);
  EXPECT_NE(read(p).find("\nchecksum = \"fnv1a64:"), std::string::npos);
  EXPECT_NO_THROW(load_controller(p, test_humanoid()));
}

TEST_F(ControllerFileTest, AMalformedChecksumIsRefused) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  std::string text = read(p);
  const std::size_t at = text.find("fnv1a64:");
  write(p, text.substr(0, at) + "sha1:" + text.substr(at + 8));
  const std::string what = error_of(p, test_humanoid());
  EXPECT_EQ(what.rfind(p.string() + ":4:12: checksum: expected \"fnv1a64:\" and 16 hex digits, got "
                                    "\"sha1:",
                       0),
            0u)
      << what;
}

// The controllers shipped with gaitlab carry their checksums and read as they are.
TEST(ShippedControllers, CarryAChecksumThatFits) {
  int files = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(GAITLAB_SOURCE_DIR) + "/evolution/pilots")) {
    if (!entry.path().string().ends_with(".controller.toml")) continue;
    ++files;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("\nchecksum = \"fnv1a64:"), std::string::npos) << entry.path();
    EXPECT_NO_THROW(read_controller_file(entry.path())) << entry.path();
  }
  EXPECT_GT(files, 0);
}

TEST_F(ControllerFileTest, UnknownVersionIsRefused) {
  const fs::path p = path("c.toml");
  save_controller(p, sample());
  std::string text = read(p);
  text.replace(text.find("format = 1"), 10, "format = 2");
  write(p, text);
  EXPECT_EQ(error_of(p, test_humanoid()),
            p.string() + ":3:10: format: version 2 is not supported (this gaitlab reads 1)");
}

// Files are read with a bound (util/read_file.h): a huge one is refused without being read.
TEST_F(ControllerFileTest, AFileLargerThanTheLimitIsRefusedUnread) {
  const fs::path p = path("huge.toml");
  write(p, "");
  fs::resize_file(p, (std::uintmax_t{64} << 20) + 1);  // sparse: no time, no disk
  EXPECT_EQ(error_of(p, test_humanoid()),
            p.string() +
                ":1:1: file: is larger than 64 MiB, the most this kind of file may hold; expected "
                "a controller file (.controller.toml)");
}

TEST_F(ControllerFileTest, MissingFileIsNamed) {
  const fs::path p = path("absent.toml");
  EXPECT_EQ(error_of(p, test_humanoid()),
            p.string() +
                ":1:1: file: cannot open (No such file or directory); expected a controller "
                "file (.controller.toml)");
}

// The second kind: a Q-network's greedy policy (control/q_policy.h).
class QPolicyFileTest : public ControllerFileTest {
 protected:
  static QPolicySpec spec() {
    QPolicySpec q;
    q.hidden = {12};
    q.action.stiffness = 0.625;
    q.ascent = {.restarts = 3, .steps = 5, .rate = 0.3};
    q.ascent_seed = 77;
    return q;
  }
  static ControllerFile sample_qnet() {
    const RobotDescription robot = test_humanoid();
    const std::vector<int> shape = q_network_shape(robot, spec());
    QNetwork net(shape, Activation::kTanh);
    net.initialize(5);
    return make_controller_file(spec(), net.parameters(), robot);
  }
  static State standing(const RobotDescription& robot) {
    State s;
    for (const BodyDesc& body : robot.bodies) {
      s.bodies.push_back({body.position.x, body.position.y});
    }
    s.joints.resize(robot.joints.size());
    return s;
  }
};

TEST_F(QPolicyFileTest, RoundTripIsBitExactAndSaysItsKind) {
  const ControllerFile saved = sample_qnet();
  EXPECT_EQ(saved.layers, (std::vector<int>{39, 12, 1}));  // the paper's 26 + 13 inputs
  save_controller(path("q.toml"), saved);
  const std::string text = read(path("q.toml"));
  EXPECT_NE(text.find("\nformat = 1\nkind = \"qnet\"\nchecksum = \"fnv1a64:"), std::string::npos)
      << text.substr(0, 300);
  EXPECT_NE(text.find("\n[qnet]\nlayers = [39, 12, 1]"), std::string::npos);
  EXPECT_NE(text.find("\nstiffness = 0.625\n"), std::string::npos);
  EXPECT_NE(text.find("\nascent_seed = 77\n"), std::string::npos);
  const ControllerFile loaded = load_controller(path("q.toml"), test_humanoid());
  EXPECT_EQ(loaded.kind, ControllerKind::kQNet);
  EXPECT_EQ(loaded.qnet, spec());
  EXPECT_EQ(loaded.layers, saved.layers);
  expect_bit_exact(saved.weights, loaded.weights);
}

TEST_F(QPolicyFileTest, TheChecksumCoversIt) {
  save_controller(path("q.toml"), sample_qnet());
  std::string text = read(path("q.toml"));
  const std::size_t at = text.find("ascent_steps = 5");
  ASSERT_NE(at, std::string::npos);
  text[at + 15] = '6';
  write(path("q.toml"), text);
  EXPECT_THROW_MESSAGE(load_controller(path("q.toml"), test_humanoid()), ControllerError,
                       "the file does not match its checksum");
}

TEST_F(QPolicyFileTest, TheLoadedPolicyActsLikeTheSavedOneEveryEpisode) {
  const RobotDescription robot = test_humanoid();
  const ControllerFile saved = sample_qnet();
  save_controller(path("q.toml"), saved);
  const std::unique_ptr<Policy> a = make_policy(saved, robot);
  const std::unique_ptr<Policy> b = make_policy(load_controller(path("q.toml"), robot), robot);
  EXPECT_EQ(a->feature_count(), 26);
  const State s = standing(robot);
  std::vector<SpringCommand> sa(13), sb(13), again(13);
  a->set_ground(WorldSettings{});
  b->set_ground(WorldSettings{});
  a->act(s, sa, {});
  b->act(s, sb, {});
  a->set_ground(WorldSettings{});  // a new episode: the restarts draw the same again
  a->act(s, again, {});
  for (int j = 0; j < 13; ++j) {
    EXPECT_EQ(sa[j].rest, sb[j].rest);
    EXPECT_EQ(sa[j].rest, again[j].rest);
    EXPECT_EQ(sa[j].stiffness, 0.625 * robot.joints[j].max_stiffness);
  }
}

TEST_F(QPolicyFileTest, IsNotAnEvolvedController) {
  EXPECT_THROW_MESSAGE(make_controller(sample_qnet(), test_humanoid()), ControllerError,
                       "a learned Q policy (kind \"qnet\") where an evolved network controller");
  // An evolved controller's file is still a Controller through make_policy.
  const std::unique_ptr<Policy> p = make_policy(sample(), test_humanoid());
  EXPECT_NE(dynamic_cast<Controller*>(p.get()), nullptr);
}

TEST_F(QPolicyFileTest, AnUnknownKindOrTheOtherKindsTableIsRefused) {
  save_controller(path("q.toml"), sample_qnet());
  std::string text = read(path("q.toml"));
  text = std::regex_replace(text, std::regex("checksum = .*\n"), "");
  write(path("kind.toml"), std::regex_replace(text, std::regex("kind = \"qnet\""), "kind = \"x\""));
  EXPECT_THROW_MESSAGE(read_controller_file(path("kind.toml")), ControllerError,
                       "kind: expected \"network\", \"qnet\" or \"qtree\", got \"x\"");
  write(path("table.toml"), std::regex_replace(text, std::regex("\\[qnet\\]"), "[network]"));
  EXPECT_THROW_MESSAGE(read_controller_file(path("table.toml")), ControllerError,
                       "network: unknown key");
}

// A tree policy's file (kind "qtree"): two linear leaves split on the first feature.
ControllerFile sample_qtree(const RobotDescription& robot) {
  QTreePolicySpec spec;
  spec.action_samples = 8;
  spec.action_seed = 5;
  TreeModel m;
  m.inputs = q_tree_inputs(robot, spec);
  m.base = 0.25;
  m.linear_leaves = true;
  m.roots = {0};
  m.feature = {0, -1, -1};
  m.threshold = {0.1, 0.0, 0.0};
  m.left = {1, 0, 1};
  m.right = {2, 0, 0};
  for (int k = 0; k < 2 * (m.inputs + 1); ++k) m.leaf_values.push_back(std::sin(1.0 + k) / 3.0);
  return make_controller_file(spec, m, robot);
}

TEST_F(QPolicyFileTest, ATreePolicyRoundTripsBitExactlyAndActsAlike) {
  const RobotDescription robot = test_humanoid();
  const ControllerFile saved = sample_qtree(robot);
  save_controller(path("t.toml"), saved);
  const std::string text = read(path("t.toml"));
  EXPECT_NE(text.find("\nformat = 1\nkind = \"qtree\"\nchecksum = \"fnv1a64:"), std::string::npos);
  EXPECT_NE(text.find("\n[trees]\n"), std::string::npos);
  const ControllerFile loaded = load_controller(path("t.toml"), robot);
  EXPECT_EQ(loaded.kind, ControllerKind::kQTree);
  EXPECT_EQ(loaded.qtree, saved.qtree);
  EXPECT_EQ(loaded.trees, saved.trees);  // every double bit for bit
  const std::unique_ptr<Policy> a = make_policy(saved, robot);
  const std::unique_ptr<Policy> b = make_policy(loaded, robot);
  const State s = standing(robot);
  std::vector<SpringCommand> sa(13), sb(13);
  a->set_ground(WorldSettings{});
  b->set_ground(WorldSettings{});
  a->act(s, sa, {});
  b->act(s, sb, {});
  for (int j = 0; j < 13; ++j) EXPECT_EQ(sa[j].rest, sb[j].rest);
  EXPECT_THROW_MESSAGE(make_controller(saved, robot), ControllerError,
                       "a learned Q policy (kind \"qtree\") where an evolved network controller");
}

TEST_F(QPolicyFileTest, ABadTreeIsRefusedWithWhatIsWrong) {
  const RobotDescription robot = test_humanoid();
  save_controller(path("t.toml"), sample_qtree(robot));
  std::string text = read(path("t.toml"));
  text = std::regex_replace(text, std::regex("checksum = .*\n"), "");
  write(path("loop.toml"),
        std::regex_replace(text, std::regex("left = \\[1, 0, 1\\]"), "left = [0, 0, 1]"));
  EXPECT_THROW_MESSAGE(read_controller_file(path("loop.toml")), ControllerError,
                       "trees: node 0: child 0 is not a later node");
  write(path("inputs.toml"), std::regex_replace(text, std::regex("inputs = 39"), "inputs = 40"));
  EXPECT_THROW_MESSAGE(read_controller_file(path("inputs.toml")), ControllerError, "trees: ");
  ControllerFile other = sample_qtree(robot);
  other.trees.inputs = 40;
  other.trees.leaf_values.resize(2 * 41, 0.0);
  save_controller(path("wide.toml"), other);
  EXPECT_THROW_MESSAGE(load_controller(path("wide.toml"), robot), ControllerError,
                       "trees of 40 inputs do not fit robot 'test_humanoid', which needs 39");
}

TEST_F(QPolicyFileTest, ANetworkOfAnotherShapeIsRefused) {
  // Made with the terrain features (32 + 13 inputs), then edited to say seed26 (26 + 13).
  QPolicySpec terrain = spec();
  terrain.features = FeatureSet::kSeed26Terrain;
  const RobotDescription robot = test_humanoid();
  QNetwork net(q_network_shape(robot, terrain), Activation::kTanh);
  save_controller(path("q.toml"), make_controller_file(terrain, net.parameters(), robot));
  std::string text = read(path("q.toml"));
  text = std::regex_replace(text, std::regex("checksum = .*\n"), "");
  write(path("q.toml"), std::regex_replace(text, std::regex("seed26_terrain"), "seed26"));
  EXPECT_THROW_MESSAGE(load_controller(path("q.toml"), robot), ControllerError,
                       "network [45, 12, 1] does not fit robot 'test_humanoid', which needs "
                       "[39, 12, 1]");
}

}  // namespace
}  // namespace gaitlab
