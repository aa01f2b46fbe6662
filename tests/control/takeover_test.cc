// Policies taking turns (control/switching_policy.h) and take-over episodes
// (control/take_over.h), with the shipped walkers on the real engines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/controller_file.h"
#include "control/episode.h"
#include "control/switching_policy.h"
#include "control/take_over.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "tests/support/engine_bounds.h"

namespace gaitlab {
namespace {

const std::string kSource = GAITLAB_SOURCE_DIR;

const RobotDescription& humanoid() {
  static const RobotDescription robot = load_robot(kSource + "/robots/models/humanoid.toml");
  return robot;
}

std::unique_ptr<Policy> walker(int n) {
  const std::string file =
      kSource + "/robots/controllers/humanoid/walker-" + std::to_string(n) + ".controller.toml";
  return make_policy(load_controller(file, humanoid()), humanoid());
}

// The springs chosen at every control step and the State each step ended in.
class Recorder final : public EpisodeObserver {
 public:
  void begin(const State& initial, const StepTerms&) override { start = initial; }
  bool observe(const EpisodeStep& step) override {
    springs.emplace_back(step.springs.begin(), step.springs.end());
    states.push_back(step.state);
    return true;
  }
  State start;
  std::vector<std::vector<SpringCommand>> springs;
  std::vector<State> states;
};

// Records the time of every State it is shown, acting as a passive robot.
class ClockProbe final : public Policy {
 public:
  int feature_count() const override { return 0; }
  void set_ground(const WorldSettings&) override {}
  void act(const State& seen, std::span<SpringCommand>, std::span<const double>) override {
    times.push_back(seen.time);
  }
  std::vector<double> times;
};

bool same(std::span<const SpringCommand> a, std::span<const SpringCommand> b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](auto& x, auto& y) {
    return x.stiffness == y.stiffness && x.rest == y.rest;
  });
}

std::vector<NamedPolicy> two_walkers() {
  std::vector<NamedPolicy> p;
  p.push_back({"one", walker(1)});
  p.push_back({"two", walker(2)});
  return p;
}

TEST(SwitchingPolicy, HandsOverAtTheScheduledControlStep) {
  const WorldSettings world = world_for(humanoid());
  EpisodeSettings settings;
  settings.seconds = 2.0;
  const int k = 45;  // 0.75 s at 60 Hz

  Episode alone(humanoid(), make_backend("box2d"));
  std::unique_ptr<Policy> one = walker(1);
  Recorder first;
  alone.run(one.get(), world, settings, 7, {&first});

  SwitchingPolicy switching(two_walkers());
  switching.set_schedule(parse_switches("0:one,0.75:two", world.control_dt, switching));
  Episode episode(humanoid(), make_backend("box2d"));
  Recorder both;
  episode.run(&switching, world, settings, 7, {&both});
  ASSERT_EQ(both.springs.size(), first.springs.size());
  for (int s = 0; s < k; ++s) EXPECT_TRUE(same(both.springs[s], first.springs[s])) << "step " << s;
  EXPECT_EQ(switching.active(), 1);

  // At step k the second walker acts on the State step k-1 ended in.
  std::unique_ptr<Policy> two = walker(2);
  two->set_ground(world);
  std::vector<SpringCommand> expected(humanoid().joints.size());
  two->act(both.states[k - 1], expected, {});
  EXPECT_TRUE(same(both.springs[k], expected));
  EXPECT_FALSE(same(both.springs[k], first.springs[k]));
}

// The policies see the episode's own time whoever acted before (a clock's rhythm goes on
// through a hand-over); select() hands over at the next act; a new episode starts with the
// first policy.
TEST(SwitchingPolicy, ThePoliciesShareTheEpisodesClock) {
  std::vector<NamedPolicy> p;
  auto a = std::make_unique<ClockProbe>();
  auto b = std::make_unique<ClockProbe>();
  ClockProbe* pa = a.get();
  ClockProbe* pb = b.get();
  p.push_back({"a", std::move(a)});
  p.push_back({"b", std::move(b)});
  SwitchingPolicy switching(std::move(p));
  switching.set_schedule({{0, 0}, {3, 1}, {5, 0}});
  const WorldSettings world = world_for(humanoid());
  switching.set_ground(world);
  State s;
  std::vector<SpringCommand> springs(humanoid().joints.size());
  for (int step = 0; step < 8; ++step) {
    s.time = 0.5 * step;
    switching.act(s, springs, {});
  }
  EXPECT_EQ(pa->times, (std::vector<double>{0.0, 0.5, 1.0, 2.5, 3.0, 3.5}));
  EXPECT_EQ(pb->times, (std::vector<double>{1.5, 2.0}));
  switching.set_schedule({});
  switching.set_ground(world);
  EXPECT_EQ(switching.active(), 0);
  switching.act(s, springs, {});
  switching.select(1);
  EXPECT_EQ(switching.active(), 0);
  switching.act(s, springs, {});
  EXPECT_EQ(switching.active(), 1);
  EXPECT_EQ(pb->times.size(), 3u);
}

std::string switch_error(const std::string& text) {
  SwitchingPolicy switching(two_walkers());
  try {
    parse_switches(text, 1.0 / 60.0, switching);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SwitchingPolicy, ASwitchListIsCheckedEntryByEntry) {
  SwitchingPolicy switching(two_walkers());
  const std::vector<PolicySwitch> s = parse_switches("0:one,6.5:two,9:one", 1.0 / 60.0, switching);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[1].step, 390);
  EXPECT_EQ(s[1].policy, 1);
  EXPECT_EQ(s[2].step, 540);
  EXPECT_EQ(switch_error("0:one,2:three"),
            "'2:three': no controller is called 'three' (the controllers: one, two)");
  EXPECT_EQ(switch_error("0:one,x:two"),
            "'x:two': 'x' is not a time in seconds (a number from 0 to 1e6)");
  EXPECT_EQ(switch_error("-1:one"),
            "'-1:one': '-1' is not a time in seconds (a number from 0 to 1e6)");
  EXPECT_EQ(switch_error("2:one,1:two"),
            "'1:two' is not after the switch before it (control steps of 0.016666666666666666 s)");
  EXPECT_EQ(
      switch_error("1:one,1.001:two"),
      "'1.001:two' is not after the switch before it (control steps of 0.016666666666666666 s)");
  EXPECT_EQ(switch_error("1:one,"), "'' is not TIME:NAME");
  EXPECT_EQ(switch_error("two"), "'two' is not TIME:NAME");
  EXPECT_THROW(SwitchingPolicy({}), std::invalid_argument);
}

TEST(SwitchingPolicy, NamedFilesSplitAtTheFirstEqualsSignAfterAWord) {
  using P = std::pair<std::string, std::string>;
  EXPECT_EQ(split_named_file("walk=a/b.toml"), P("walk", "a/b.toml"));
  EXPECT_EQ(split_named_file("jump-2=x=y.toml"), P("jump-2", "x=y.toml"));
  EXPECT_EQ(split_named_file("a/b=c.toml"), P("", "a/b=c.toml"));
  EXPECT_EQ(split_named_file("=c.toml"), P("", "=c.toml"));
  EXPECT_EQ(split_named_file("2x=c.toml"), P("", "2x=c.toml"));
  EXPECT_EQ(split_named_file("plain.toml"), P("", "plain.toml"));
}

class TakeOver : public ::testing::TestWithParam<std::string> {};

// A take-over episode starts in the state it was given, at its time: every body's pose and
// velocity as the State read back after the reset reports them, within what the engine's own
// storage keeps (Box2D's floats, a body's origin and centre of mass converted both ways).
TEST_P(TakeOver, StartsInTheRecordedState) {
  const std::string backend = GetParam();
  const WorldSettings world = world_for(humanoid());
  Episode episode(humanoid(), make_backend(backend));
  std::unique_ptr<Policy> source = walker(1);
  const TakeOverStarts starts(episode, *source, world, EpisodeSettings{}, 0, 1.0, 3.0);
  EXPECT_EQ(starts.count(), 121);
  EXPECT_NEAR(starts.time(0), 1.0, 1e-9);
  EXPECT_NEAR(starts.time(starts.count() - 1), 3.0, 1e-9);
  double worst = 0.0;
  for (int i : {0, 60, 120}) {
    Recorder r;
    EpisodeSettings one;
    one.seconds = 1.0 / 60.0;
    std::unique_ptr<Policy> taker = walker(2);
    episode.run(taker.get(), world, one, 3, {&r}, starts.start(i));
    EXPECT_EQ(r.start.time, starts.time(i));
    EXPECT_NEAR(r.states.back().time, starts.time(i) + one.seconds, 1e-12);
    const std::span<const BodyState> want = starts.state(i);
    for (std::size_t b = 0; b < want.size(); ++b) {
      const BodyState& got = r.start.bodies[b];
      for (auto [x, y] : {std::pair{got.x, want[b].x},
                          {got.y, want[b].y},
                          {got.angle, want[b].angle},
                          {got.vx, want[b].vx},
                          {got.vy, want[b].vy},
                          {got.omega, want[b].omega}}) {
        worst = std::max(worst, std::abs(x - y));
      }
    }
  }
  EXPECT_WITHIN_ENGINE_BOUND(backend, "state_error", worst, 1e-6);
}

TEST_P(TakeOver, TheStartIsDrawnFromTheEpisodeSeedAlone) {
  const WorldSettings world = world_for(humanoid());
  Episode episode(humanoid(), make_backend(GetParam()));
  std::unique_ptr<Policy> source = walker(1);
  const TakeOverStarts starts(episode, *source, world, EpisodeSettings{}, 0, 1.0, 2.0);
  const TakeOverStarts again(episode, *source, world, EpisodeSettings{}, 0, 1.0, 2.0);
  std::set<int> seen;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const int i = starts.pick(seed);
    ASSERT_GE(i, 0);
    ASSERT_LT(i, starts.count());
    EXPECT_EQ(i, again.pick(seed));
    seen.insert(i);
  }
  EXPECT_GT(seen.size(), 40u);  // 200 draws of 61 states
  for (int i = 0; i < starts.count(); ++i) {
    const auto a = starts.state(i);
    const auto b = again.state(i);
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].x, b[k].x);
  }
}

TEST_P(TakeOver, ASourceThatFailsBeforeTheEarliestTimeIsAnError) {
  const WorldSettings world = world_for(humanoid());
  Episode episode(humanoid(), make_backend(GetParam()));
  std::unique_ptr<Policy> source = walker(1);
  EXPECT_THROW(TakeOverStarts(episode, *source, world, EpisodeSettings{}, 0, 0.0, 1.0), Error);
  EXPECT_THROW(TakeOverStarts(episode, *source, world, EpisodeSettings{}, 0, 2.0, 1.0), Error);
}

INSTANTIATE_TEST_SUITE_P(Backends, TakeOver, ::testing::ValuesIn(backend_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace gaitlab
