#include "learning/replay_buffer.h"

#include <algorithm>
#include <string>

#include "learning/error.h"
#include "util/random.h"

namespace gaitlab {

ReplayBuffer::ReplayBuffer(int capacity, int state_size, int action_size)
    : capacity_(capacity), state_size_(state_size), action_size_(action_size) {
  if (capacity < 1 || state_size < 1 || action_size < 1) {
    throw LearnError("replay buffer: capacity " + std::to_string(capacity) + ", state size " +
                     std::to_string(state_size) + ", action size " + std::to_string(action_size) +
                     " (each must be >= 1)");
  }
  const auto n = static_cast<std::size_t>(capacity);
  states_.assign(n * state_size, 0.0);
  next_states_.assign(n * state_size, 0.0);
  actions_.assign(n * action_size, 0.0);
  rewards_.assign(n, 0.0);
  terminal_.assign(n, 0);
}

void ReplayBuffer::add(const Transition& t) {
  if (static_cast<int>(t.state.size()) != state_size_ ||
      static_cast<int>(t.next_state.size()) != state_size_ ||
      static_cast<int>(t.action.size()) != action_size_) {
    throw LearnError("replay buffer: a transition of " + std::to_string(t.state.size()) + ", " +
                     std::to_string(t.action.size()) + ", " + std::to_string(t.next_state.size()) +
                     " values for states of " + std::to_string(state_size_) + " and actions of " +
                     std::to_string(action_size_));
  }
  const auto i = static_cast<std::size_t>(next_);
  std::copy(t.state.begin(), t.state.end(), states_.begin() + i * state_size_);
  std::copy(t.next_state.begin(), t.next_state.end(), next_states_.begin() + i * state_size_);
  std::copy(t.action.begin(), t.action.end(), actions_.begin() + i * action_size_);
  rewards_[i] = t.reward;
  terminal_[i] = t.terminal ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  ++added_;
}

Transition ReplayBuffer::at(int i) const {
  const auto k = static_cast<std::size_t>(i);
  const auto s = static_cast<std::size_t>(state_size_);
  const auto a = static_cast<std::size_t>(action_size_);
  return {std::span<const double>(states_).subspan(k * s, s),
          std::span<const double>(actions_).subspan(k * a, a), rewards_[k],
          std::span<const double>(next_states_).subspan(k * s, s), terminal_[k] != 0};
}

int ReplayBuffer::sample(std::mt19937_64& rng) const {
  // uniform01 < 1, so the index is < size_.
  return static_cast<int>(uniform01(rng) * size_);
}

void ReplayBuffer::save(ByteWriter& out) const {
  out.u32(static_cast<std::uint32_t>(capacity_));
  out.u32(static_cast<std::uint32_t>(state_size_));
  out.u32(static_cast<std::uint32_t>(action_size_));
  out.u32(static_cast<std::uint32_t>(size_));
  out.u32(static_cast<std::uint32_t>(next_));
  out.u64(added_);
  // Only the filled part: a buffer far from full saves small.
  const auto n = static_cast<std::size_t>(size_);
  out.f64s(std::span<const double>(states_).first(n * state_size_));
  out.f64s(std::span<const double>(actions_).first(n * action_size_));
  out.f64s(std::span<const double>(rewards_).first(n));
  out.f64s(std::span<const double>(next_states_).first(n * state_size_));
  out.raw(std::string_view(reinterpret_cast<const char*>(terminal_.data()), n));
}

void ReplayBuffer::load(ByteReader& in) {
  const auto capacity = static_cast<int>(in.u32());
  const auto state_size = static_cast<int>(in.u32());
  const auto action_size = static_cast<int>(in.u32());
  if (capacity != capacity_ || state_size != state_size_ || action_size != action_size_) {
    throw CheckpointError("replay buffer of capacity " + std::to_string(capacity) + " for " +
                          std::to_string(state_size) + " + " + std::to_string(action_size) +
                          " values, the config's is " + std::to_string(capacity_) + " for " +
                          std::to_string(state_size_) + " + " + std::to_string(action_size_));
  }
  const auto size = static_cast<int>(in.u32());
  const auto next = static_cast<int>(in.u32());
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_) {
    throw CheckpointError("replay buffer: bad size or position");
  }
  const std::uint64_t added = in.u64();
  const auto n = static_cast<std::size_t>(size);
  const std::vector<double> states = in.f64s();
  const std::vector<double> actions = in.f64s();
  const std::vector<double> rewards = in.f64s();
  const std::vector<double> next_states = in.f64s();
  if (states.size() != n * state_size_ || actions.size() != n * action_size_ ||
      rewards.size() != n || next_states.size() != n * state_size_) {
    throw CheckpointError("replay buffer: the arrays do not fit its size");
  }
  const std::string_view terminal = in.raw(n);
  size_ = size;
  next_ = next;
  added_ = added;
  std::copy(states.begin(), states.end(), states_.begin());
  std::copy(actions.begin(), actions.end(), actions_.begin());
  std::copy(rewards.begin(), rewards.end(), rewards_.begin());
  std::copy(next_states.begin(), next_states.end(), next_states_.begin());
  std::copy(terminal.begin(), terminal.end(), terminal_.begin());
}

}  // namespace gaitlab
