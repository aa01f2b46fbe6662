#include "search/graph_search.h"

#include <gtest/gtest.h>

#include <map>
#include <queue>

namespace gaitlab {
namespace {

// A small weighted graph with a known cheapest path, 0 -> 5:
//   0 -1- 1 -1- 2 -5- 5          cost 7 that way
//   0 -2- 3 -2- 4 -1- 5          cost 5: the cheapest
//   1 -1- 4                      0 1 4 5: cost 3 -- cheaper still
// and a dead end 2 -1- 6. The heuristic is each node's true cost to 5 minus a little (so it is
// admissible but not perfect), the goal's 0.
struct SmallGraph {
  using Node = int;
  std::multimap<int, std::pair<int, double>> edges = {
      {0, {1, 1.0}}, {1, {2, 1.0}}, {2, {5, 5.0}}, {0, {3, 2.0}}, {3, {4, 2.0}},
      {4, {5, 1.0}}, {1, {4, 1.0}}, {2, {6, 1.0}}, {6, {2, 1.0}}, {4, {1, 1.0}}};
  std::map<int, double> h = {{0, 2.5}, {1, 1.5}, {2, 4.0}, {3, 2.5}, {4, 0.5}, {5, 0.0}, {6, 4.5}};
  int goal = 5;
  int expansions = 0;

  int root() { return 0; }
  void expand(int n, std::vector<Successor<int>>& out) {
    ++expansions;
    out.clear();
    const auto [from, to] = edges.equal_range(n);
    for (auto it = from; it != to; ++it) out.push_back({it->second.first, it->second.second});
  }
  double heuristic(int n) const { return h.at(n); }
  bool is_goal(int n) const { return n == goal; }
  std::uint64_t key(int n) const { return static_cast<std::uint64_t>(n); }
};

// The true cheapest cost from each node to the goal, by Dijkstra on the reversed edges.
std::map<int, double> true_costs(const SmallGraph& g) {
  std::map<int, double> cost;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  open.push({0.0, g.goal});
  while (!open.empty()) {
    const auto [c, n] = open.top();
    open.pop();
    if (cost.contains(n)) continue;
    cost[n] = c;
    for (const auto& [from, edge] : g.edges) {
      if (edge.first == n && !cost.contains(from)) open.push({c + edge.second, from});
    }
  }
  return cost;
}

TEST(GraphSearch, TheSmallGraphsHeuristicIsAdmissible) {
  SmallGraph g;
  const std::map<int, double> cost = true_costs(g);
  for (const auto& [node, h] : g.h) {
    if (cost.contains(node)) EXPECT_LE(h, cost.at(node)) << "node " << node;
  }
  EXPECT_DOUBLE_EQ(cost.at(0), 3.0);
}

TEST(GraphSearch, IdaStarFindsTheCheapestPath) {
  SmallGraph g;
  const SearchResult<int> r = ida_star(g, SearchLimits{});
  ASSERT_EQ(r.status, SearchStatus::kFound);
  EXPECT_EQ(r.path, (std::vector<int>{0, 1, 4, 5}));
  EXPECT_DOUBLE_EQ(r.cost, 3.0);
  EXPECT_GE(r.iterations, 2);  // h(0) = 2.5 < 3: one bound raised
}

TEST(GraphSearch, AStarFindsTheCheapestPathAndWeightedAStarOneWithinItsWeight) {
  SmallGraph g;
  const SearchResult<int> a = weighted_a_star(g, 1.0, SearchLimits{}, [](const SearchProgress&) {});
  ASSERT_EQ(a.status, SearchStatus::kFound);
  EXPECT_EQ(a.path, (std::vector<int>{0, 1, 4, 5}));
  EXPECT_DOUBLE_EQ(a.cost, 3.0);
  SmallGraph g3;
  const SearchResult<int> w =
      weighted_a_star(g3, 3.0, SearchLimits{}, [](const SearchProgress&) {});
  ASSERT_EQ(w.status, SearchStatus::kFound);
  EXPECT_LE(w.cost, 3.0 * 3.0);
}

TEST(GraphSearch, AnUnreachableGoalExhaustsTheGraph) {
  SmallGraph g;
  g.goal = 7;  // no edge leads there
  for (auto& [node, h] : g.h) h = 0.0;
  g.h[7] = 0.0;
  EXPECT_EQ(ida_star(g, SearchLimits{}).status, SearchStatus::kExhausted);
  SmallGraph g2 = g;
  EXPECT_EQ(weighted_a_star(g2, 1.0, SearchLimits{}, [](const SearchProgress&) {}).status,
            SearchStatus::kExhausted);
}

TEST(GraphSearch, TheLimitsEndTheSearch) {
  SmallGraph g;
  SearchLimits limits;
  limits.nodes = 2;
  const SearchResult<int> r = ida_star(g, limits);
  EXPECT_EQ(r.status, SearchStatus::kNodeLimit);
  EXPECT_EQ(r.expanded, 2);
  SearchLimits shallow;
  shallow.depth = 2;  // the cheapest path has 3 edges, the only others more
  SmallGraph g2;
  EXPECT_EQ(ida_star(g2, shallow).status, SearchStatus::kExhausted);
}

TEST(GraphSearch, DuplicatesAreExpandedOnce) {
  // 0 reaches 1 directly and through 4 (0 1 4 1 ...): with the key a node's number, node 1 is
  // reached at cost 1 and never again at more.
  SmallGraph g;
  const SearchResult<int> r = weighted_a_star(g, 1.0, SearchLimits{}, [](const SearchProgress&) {});
  EXPECT_GT(r.pruned, 0);
  EXPECT_LE(g.expansions, 5);
}

}  // namespace
}  // namespace gaitlab
