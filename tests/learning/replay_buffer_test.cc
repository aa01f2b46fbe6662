#include "learning/replay_buffer.h"

#include <gtest/gtest.h>

#include <vector>

#include "learning/error.h"

namespace gaitlab {
namespace {

void add(ReplayBuffer& buffer, double value) {
  const std::vector<double> s = {value, value + 0.5};
  const std::vector<double> a = {value / 10};
  const std::vector<double> next = {value + 1, value + 1.5};
  buffer.add({s, a, -value, next, value > 2.5});
}

TEST(ReplayBufferTest, KeepsTheLastCapacityTransitions) {
  ReplayBuffer buffer(3, 2, 1);
  for (int i = 0; i < 5; ++i) add(buffer, i);
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer.added(), 5u);
  // 3 and 4 replaced 0 and 1 in the ring; 2 is still where it went.
  std::vector<double> first;
  for (int i = 0; i < 3; ++i) first.push_back(buffer.at(i).state[0]);
  EXPECT_EQ(first, (std::vector<double>{3, 4, 2}));
  const Transition t = buffer.at(1);
  EXPECT_EQ(t.action[0], 0.4);
  EXPECT_EQ(t.reward, -4.0);
  EXPECT_EQ(t.next_state[1], 5.5);
  EXPECT_TRUE(t.terminal);
  EXPECT_FALSE(buffer.at(2).terminal);
}

TEST(ReplayBufferTest, SamplesEveryStoredIndexFromItsSeed) {
  ReplayBuffer buffer(10, 2, 1);
  for (int i = 0; i < 4; ++i) add(buffer, i);
  std::mt19937_64 a(42), b(42);
  std::vector<int> seen(4, 0);
  for (int k = 0; k < 400; ++k) {
    const int i = buffer.sample(a);
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 4);
    ++seen[static_cast<std::size_t>(i)];
    EXPECT_EQ(buffer.sample(b), i);
  }
  for (int n : seen) EXPECT_GT(n, 60);  // 100 expected of each
}

TEST(ReplayBufferTest, SavesAndLoadsBitExactly) {
  ReplayBuffer buffer(4, 2, 1);
  for (int i = 0; i < 6; ++i) add(buffer, i * 0.1);
  ByteWriter out;
  buffer.save(out);
  ReplayBuffer back(4, 2, 1);
  ByteReader in(out.bytes());
  back.load(in);
  EXPECT_TRUE(in.at_end());
  ByteWriter again;
  back.save(again);
  EXPECT_EQ(again.bytes(), out.bytes());
  ReplayBuffer other(5, 2, 1);
  ByteReader in2(out.bytes());
  EXPECT_THROW(other.load(in2), CheckpointError);
}

TEST(ReplayBufferTest, RefusesTransitionsOfTheWrongSize) {
  ReplayBuffer buffer(4, 2, 1);
  const std::vector<double> s = {1.0};
  const std::vector<double> a = {0.5};
  EXPECT_THROW(buffer.add({s, a, 0.0, s, false}), LearnError);
  EXPECT_THROW(ReplayBuffer(0, 2, 1), LearnError);
}

}  // namespace
}  // namespace gaitlab
