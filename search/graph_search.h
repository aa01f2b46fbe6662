// Heuristic search over an implicit graph: IDA* (Korf 1985) and, beside it, weighted A* (Pohl
// 1970) for when IDA*'s iterations run out of time. Both are generic over a problem (the
// SearchProblem concept): a root, the successors of a node with the cost of each edge, a
// heuristic, a goal test and a key that says which nodes count as the same state. The step
// cycle search (search/step_cycle.h) is one problem; a small known graph is another (the tests).
//
// Duplicate detection: both keep, per key, the least cost g at which a node of that key was
// reached (IDA*: within the current iteration, so that each iteration is the depth-first
// search of Korf's paper with a transposition table; A*: for the whole search, its closed
// set). A node reached again at a cost no less than the recorded one is pruned. With exact
// keys (a node's full state) this keeps IDA* optimal for an admissible heuristic; with
// quantized keys, nodes that differ by less than the quantum are taken to be the same, which is
// what makes a search of a continuous world finite, and the price of that is optimality.
//
// Limits: nodes expanded, depth (edges from the root) and wall time. Nodes and depth are
// deterministic; hitting the time limit makes the result depend on the machine (the result
// says which limit ended the search).
#pragma once

#include <algorithm>
#include <chrono>
#include <concepts>
#include <cstdint>
#include <limits>
#include <queue>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace gaitlab {

template <class Node>
struct Successor {
  Node node;
  double cost = 1.0;  // of the edge from the parent, > 0
};

// What a search needs to know about its graph.
template <class P>
concept SearchProblem = requires(P& p, const typename P::Node& n,
                                 std::vector<Successor<typename P::Node>>& out) {
  { p.root() } -> std::convertible_to<typename P::Node>;
  // Replaces `out` with n's successors, in a fixed order (ties are broken by it).
  p.expand(n, out);
  { p.heuristic(n) } -> std::convertible_to<double>;
  { p.is_goal(n) } -> std::convertible_to<bool>;
  { p.key(n) } -> std::convertible_to<std::uint64_t>;
};

struct SearchLimits {
  std::int64_t nodes = 1'000'000;                            // expansions
  int depth = 1000;                                          // edges from the root
  double seconds = std::numeric_limits<double>::infinity();  // wall time
};

enum class SearchStatus {
  kFound,      // a goal node: `path`
  kExhausted,  // no goal within the depth limit (every branch pruned or at the limit)
  kNodeLimit,
  kTimeLimit,
};

constexpr std::string_view to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::kFound:
      return "found";
    case SearchStatus::kExhausted:
      return "exhausted";
    case SearchStatus::kNodeLimit:
      return "node limit";
    case SearchStatus::kTimeLimit:
      return "time limit";
  }
  return "?";
}

// A search's progress, for a live line: called after each expansion.
struct SearchProgress {
  std::int64_t expanded = 0;
  std::int64_t generated = 0;
  int iteration = 0;    // IDA*: the current iteration (1 for A*)
  double bound = 0.0;   // IDA*: the current iteration's bound on f; A*: the best f on the open
  double best_h = 0.0;  // the least heuristic of any node reached so far
  int depth = 0;        // of the node just expanded
};

template <class Node>
struct SearchResult {
  SearchStatus status = SearchStatus::kExhausted;
  std::vector<Node> path;  // root to goal when found
  double cost = 0.0;       // the path's
  std::int64_t expanded = 0;
  std::int64_t generated = 0;
  std::int64_t pruned = 0;  // successors dropped as duplicates
  int iterations = 0;       // IDA*'s bounds tried (1 for A*)
  int max_depth = 0;        // the deepest node expanded
  double best_h = std::numeric_limits<double>::infinity();
  double seconds = 0.0;
};

namespace search_detail {

class Clock {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Costs are sums of doubles: f within this of the bound counts as within it.
inline constexpr double kCostTolerance = 1e-9;

template <SearchProblem P, class OnProgress>
class IdaStar {
 public:
  using Node = typename P::Node;
  IdaStar(P& problem, const SearchLimits& limits, OnProgress& progress)
      : p_(problem), limits_(limits), progress_(progress) {}

  SearchResult<Node> run() {
    path_.push_back(p_.root());
    const double h0 = p_.heuristic(path_.front());
    result_.best_h = h0;
    bound_ = h0;
    while (true) {
      ++result_.iterations;
      seen_.clear();
      seen_[p_.key(path_.front())] = 0.0;
      next_bound_ = std::numeric_limits<double>::infinity();
      const Outcome o = dfs(0.0);
      if (o == Outcome::kFound) {
        result_.status = SearchStatus::kFound;
        result_.path = path_;
        break;
      }
      if (o == Outcome::kStopped) break;
      if (next_bound_ == std::numeric_limits<double>::infinity()) {
        result_.status = SearchStatus::kExhausted;
        break;
      }
      bound_ = next_bound_;
    }
    result_.seconds = clock_.seconds();
    return result_;
  }

 private:
  enum class Outcome { kFound, kNotFound, kStopped };

  Outcome dfs(double g) {
    const Node& node = path_.back();
    const double f = g + p_.heuristic(node);
    if (f > bound_ + kCostTolerance) {
      next_bound_ = std::min(next_bound_, f);
      return Outcome::kNotFound;
    }
    if (p_.is_goal(node)) {
      result_.cost = g;
      return Outcome::kFound;
    }
    const int depth = static_cast<int>(path_.size()) - 1;
    if (depth >= limits_.depth) return Outcome::kNotFound;
    if (result_.expanded >= limits_.nodes) {
      result_.status = SearchStatus::kNodeLimit;
      return Outcome::kStopped;
    }
    if (clock_.seconds() > limits_.seconds) {
      result_.status = SearchStatus::kTimeLimit;
      return Outcome::kStopped;
    }
    std::vector<Successor<Node>> children;
    p_.expand(node, children);
    ++result_.expanded;
    result_.generated += static_cast<std::int64_t>(children.size());
    result_.max_depth = std::max(result_.max_depth, depth);
    // The most promising first: by f, ties in the problem's order.
    std::vector<std::pair<double, std::size_t>> order;
    order.reserve(children.size());
    for (std::size_t i = 0; i < children.size(); ++i) {
      const double h = p_.heuristic(children[i].node);
      result_.best_h = std::min(result_.best_h, h);
      order.emplace_back(g + children[i].cost + h, i);
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    progress_(SearchProgress{result_.expanded, result_.generated, result_.iterations, bound_,
                             result_.best_h, depth});
    for (const auto& [child_f, i] : order) {
      const double child_g = g + children[i].cost;
      const std::uint64_t key = p_.key(children[i].node);
      const auto it = seen_.find(key);
      if (it != seen_.end() && it->second <= child_g + kCostTolerance) {
        ++result_.pruned;
        continue;
      }
      seen_[key] = child_g;
      path_.push_back(std::move(children[i].node));
      const Outcome o = dfs(child_g);
      if (o != Outcome::kNotFound) return o;
      path_.pop_back();
    }
    return Outcome::kNotFound;
  }

  P& p_;
  SearchLimits limits_;
  OnProgress& progress_;
  Clock clock_;
  std::vector<Node> path_;
  std::unordered_map<std::uint64_t, double> seen_;
  double bound_ = 0.0;
  double next_bound_ = 0.0;
  SearchResult<Node> result_;
};

}  // namespace search_detail

// IDA*: depth-first searches bounded by f = g + h, the bound raised to the least f that passed
// it, until a goal is within the bound. With an admissible heuristic (never more than the true
// cost to a goal) and exact keys, the first goal found is a cheapest one.
template <SearchProblem P, class OnProgress>
SearchResult<typename P::Node> ida_star(P& problem, const SearchLimits& limits,
                                        OnProgress&& progress) {
  search_detail::IdaStar<P, std::remove_reference_t<OnProgress>> search(problem, limits, progress);
  return search.run();
}
template <SearchProblem P>
SearchResult<typename P::Node> ida_star(P& problem, const SearchLimits& limits) {
  return ida_star(problem, limits, [](const SearchProgress&) {});
}

// Weighted A*: best first by f = g + weight h (weight 1: A*, optimal with an admissible
// heuristic; weight > 1: greedier, a path at most `weight` times the cheapest). Ties go to the
// lower h, then to the node generated first.
template <SearchProblem P, class OnProgress>
SearchResult<typename P::Node> weighted_a_star(P& problem, double weight,
                                               const SearchLimits& limits, OnProgress&& progress) {
  using Node = typename P::Node;
  struct Entry {
    Node node;
    double g = 0.0;
    int parent = -1;  // index into `entries`
    int depth = 0;
  };
  struct Open {
    double f, h;
    int index;
  };
  const auto later = [](const Open& a, const Open& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.h != b.h) return a.h > b.h;
    return a.index > b.index;
  };
  search_detail::Clock clock;
  SearchResult<Node> result;
  result.iterations = 1;
  std::vector<Entry> entries;
  std::priority_queue<Open, std::vector<Open>, decltype(later)> open(later);
  std::unordered_map<std::uint64_t, double> best_g;
  entries.push_back({problem.root(), 0.0, -1, 0});
  const double h0 = problem.heuristic(entries[0].node);
  result.best_h = h0;
  open.push({weight * h0, h0, 0});
  best_g[problem.key(entries[0].node)] = 0.0;
  std::vector<Successor<Node>> children;
  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    const Entry& e = entries[static_cast<std::size_t>(top.index)];
    if (best_g[problem.key(e.node)] < e.g - search_detail::kCostTolerance) continue;  // stale
    if (problem.is_goal(e.node)) {
      result.status = SearchStatus::kFound;
      result.cost = e.g;
      for (int i = top.index; i >= 0; i = entries[static_cast<std::size_t>(i)].parent) {
        result.path.push_back(entries[static_cast<std::size_t>(i)].node);
      }
      std::reverse(result.path.begin(), result.path.end());
      result.seconds = clock.seconds();
      return result;
    }
    if (e.depth >= limits.depth) continue;
    if (result.expanded >= limits.nodes) {
      result.status = SearchStatus::kNodeLimit;
      break;
    }
    if (clock.seconds() > limits.seconds) {
      result.status = SearchStatus::kTimeLimit;
      break;
    }
    problem.expand(e.node, children);
    ++result.expanded;
    result.generated += static_cast<std::int64_t>(children.size());
    result.max_depth = std::max(result.max_depth, e.depth);
    const double g = e.g;
    const int depth = e.depth;
    progress(SearchProgress{result.expanded, result.generated, 1, top.f, result.best_h, depth});
    for (Successor<Node>& child : children) {
      const double child_g = g + child.cost;
      const std::uint64_t key = problem.key(child.node);
      const auto it = best_g.find(key);
      if (it != best_g.end() && it->second <= child_g + search_detail::kCostTolerance) {
        ++result.pruned;
        continue;
      }
      best_g[key] = child_g;
      const double h = problem.heuristic(child.node);
      result.best_h = std::min(result.best_h, h);
      const int index = static_cast<int>(entries.size());
      entries.push_back({std::move(child.node), child_g, top.index, depth + 1});
      open.push({child_g + weight * h, h, index});
    }
  }
  result.seconds = clock.seconds();
  return result;
}

}  // namespace gaitlab
