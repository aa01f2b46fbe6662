// Experience replay (Lin 1992; Mnih et al. 2015): the last `capacity` transitions
// (s, a, r, s', terminal), from which each update draws a batch uniformly at random, so that
// successive updates are not fed successive, strongly correlated states. A ring: once full, a
// new transition replaces the oldest. Stored flat (one array per field), filled without
// allocation once the constructor has made the arrays; saved bit-exactly for resume.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "util/bytes.h"

namespace gaitlab {

// One transition as the learner sees it: the features and action of a control step, its
// reward, the features after it, and whether the episode ended there for good (a fall; not the
// end of the time, after which the robot would have gone on).
struct Transition {
  std::span<const double> state;
  std::span<const double> action;
  double reward = 0.0;
  std::span<const double> next_state;
  bool terminal = false;
};

class ReplayBuffer {
 public:
  // Throws LearnError unless capacity >= 1 and the sizes >= 1.
  ReplayBuffer(int capacity, int state_size, int action_size);

  int capacity() const { return capacity_; }
  int size() const { return size_; }
  // Transitions added so far (the ones replaced included).
  std::uint64_t added() const { return added_; }

  // Throws LearnError on fields of the wrong size.
  void add(const Transition& t);
  // Transition i (0 .. size() - 1; the order of the ring, not of time). Its spans point into
  // the buffer until the next add().
  Transition at(int i) const;
  // A uniform index in [0, size()); size() must be > 0.
  int sample(std::mt19937_64& rng) const;

  void save(ByteWriter& out) const;
  // Throws CheckpointError if the saved buffer has another capacity or sizes.
  void load(ByteReader& in);

 private:
  int capacity_, state_size_, action_size_;
  int size_ = 0;
  int next_ = 0;  // where the next transition goes
  std::uint64_t added_ = 0;
  std::vector<double> states_, actions_, rewards_, next_states_;
  std::vector<std::uint8_t> terminal_;
};

}  // namespace gaitlab
