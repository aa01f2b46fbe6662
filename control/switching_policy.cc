#include "control/switching_policy.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "control/controller_file.h"
#include "util/format.h"

namespace gaitlab {

SwitchingPolicy::SwitchingPolicy(std::vector<NamedPolicy> policies)
    : policies_(std::move(policies)) {
  if (policies_.empty()) throw std::invalid_argument("no policy to switch between");
  for (std::size_t i = 0; i < policies_.size(); ++i) {
    if (policies_[i].policy == nullptr) throw std::invalid_argument("a policy is missing");
    for (std::size_t j = 0; j < i; ++j) {
      if (policies_[j].name == policies_[i].name) {
        throw std::invalid_argument("two controllers are called " +
                                    quote_for_message(policies_[i].name));
      }
    }
  }
}

void SwitchingPolicy::set_schedule(std::vector<PolicySwitch> schedule) {
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    const PolicySwitch& s = schedule[i];
    if (s.policy < 0 || s.policy >= size()) {
      throw std::invalid_argument("switch " + std::to_string(i + 1) + " names policy " +
                                  std::to_string(s.policy) + " of " + std::to_string(size()));
    }
    if (s.step < 0 || (i > 0 && s.step <= schedule[i - 1].step)) {
      throw std::invalid_argument("switch " + std::to_string(i + 1) +
                                  " is not after the one before it");
    }
  }
  schedule_ = std::move(schedule);
}

void SwitchingPolicy::select(int index) {
  if (index < 0 || index >= size()) {
    throw std::invalid_argument("no policy " + std::to_string(index) + " of " +
                                std::to_string(size()));
  }
  pending_ = index;
}

const std::string& SwitchingPolicy::name(int index) const {
  return policies_.at(static_cast<std::size_t>(index)).name;
}

int SwitchingPolicy::find(std::string_view name) const {
  for (int i = 0; i < size(); ++i) {
    if (policies_[static_cast<std::size_t>(i)].name == name) return i;
  }
  return -1;
}

int SwitchingPolicy::feature_count() const {
  int most = 0;
  for (const NamedPolicy& p : policies_) most = std::max(most, p.policy->feature_count());
  return most;
}

void SwitchingPolicy::set_ground(const WorldSettings& settings) {
  for (NamedPolicy& p : policies_) p.policy->set_ground(settings);
  step_ = 0;
  next_switch_ = 0;
  pending_ = -1;
  active_ = 0;
}

void SwitchingPolicy::act(const State& seen, std::span<SpringCommand> springs,
                          std::span<const double> feature_noise) {
  if (pending_ >= 0) {
    active_ = pending_;
    pending_ = -1;
  }
  while (next_switch_ < schedule_.size() && schedule_[next_switch_].step <= step_) {
    active_ = schedule_[next_switch_++].policy;
  }
  ++step_;
  Policy& policy = *policies_[static_cast<std::size_t>(active_)].policy;
  if (!feature_noise.empty())
    feature_noise = feature_noise.first(static_cast<std::size_t>(policy.feature_count()));
  policy.act(seen, springs, feature_noise);
}

std::unique_ptr<SwitchingPolicy> load_named_policies(const std::vector<std::string>& given,
                                                     const RobotDescription& robot) {
  std::vector<NamedPolicy> policies;
  for (const std::string& text : given) {
    auto [name, file] = split_named_file(text);
    if (name.empty()) {
      if (given.size() > 1) {
        throw std::invalid_argument(quote_for_message(text) +
                                    ": with more than one controller, each is NAME=FILE");
      }
      name = std::filesystem::path(file).stem().stem().string();
    }
    policies.push_back({name, make_policy(load_controller(file, robot), robot)});
  }
  return std::make_unique<SwitchingPolicy>(std::move(policies));
}

std::pair<std::string, std::string> split_named_file(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || !std::isalpha(static_cast<unsigned char>(text[0])))
    return {"", text};
  for (std::size_t i = 0; i < eq; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (!std::isalnum(c) && c != '_' && c != '-') return {"", text};
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {

double parse_seconds(std::string_view text, const std::string& entry) {
  double t = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), t);
  if (ec != std::errc() || end != text.data() + text.size() || !(t >= 0.0 && t <= 1e6)) {
    throw std::invalid_argument(quote_for_message(entry) + ": " + quote_for_message(text) +
                                " is not a time in seconds (a number from 0 to 1e6)");
  }
  return t;
}

}  // namespace

std::vector<PolicySwitch> parse_switches(const std::string& text, double control_dt,
                                         const SwitchingPolicy& policies) {
  std::vector<PolicySwitch> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    const std::string entry = text.substr(begin, comma - begin);
    const std::size_t colon = entry.find(':');
    if (colon == std::string::npos) {
      throw std::invalid_argument(quote_for_message(entry) + " is not TIME:NAME");
    }
    const double t = parse_seconds(std::string_view(entry).substr(0, colon), entry);
    const std::string name = entry.substr(colon + 1);
    const int index = policies.find(name);
    if (index < 0) {
      std::string known;
      for (int i = 0; i < policies.size(); ++i) known += (i ? ", " : "") + policies.name(i);
      throw std::invalid_argument(quote_for_message(entry) + ": no controller is called " +
                                  quote_for_message(name) + " (the controllers: " + known + ")");
    }
    const int step = static_cast<int>(std::lround(t / control_dt));
    if (!out.empty() && step <= out.back().step) {
      throw std::invalid_argument(quote_for_message(entry) +
                                  " is not after the switch before it (control steps of " +
                                  format_double(control_dt) + " s)");
    }
    out.push_back({step, index});
    begin = comma + 1;
  }
  return out;
}

}  // namespace gaitlab
