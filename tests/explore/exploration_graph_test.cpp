// What the robot knows of the graph: edges learned at a node, ends learned by driving, frontiers,
// and shortest routes over what it has driven (checked against every route by brute force).

#include "camnet/explore/exploration_graph.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <map>

namespace camnet {
namespace {

// A square 0-1-2-3-0 with a diagonal 0-2: edge i joins kEnds[i], lengths kLength[i].
constexpr int kEnds[5][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}};
constexpr double kLength[5] = {3.0, 4.0, 3.0, 4.0, 5.0};

std::vector<EdgeAtNode> EdgesAt(int node) {
  std::vector<EdgeAtNode> out;
  for (int e = 0; e < 5; ++e) {
    if (kEnds[e][0] == node || kEnds[e][1] == node) out.push_back({e, kLength[e]});
  }
  return out;
}

ExplorationGraph Drive(const std::vector<int>& edges) {
  ExplorationGraph g;
  int node = 0;
  g.Visit(0, EdgesAt(0));
  for (int e : edges) {
    const int to = kEnds[e][0] == node ? kEnds[e][1] : kEnds[e][0];
    g.Visit(to, EdgesAt(to));
    g.Drove(e, node, to);
    node = to;
  }
  return g;
}

TEST(ExplorationGraph, LearnsEdgesAtNodesAndEndsByDriving) {
  const ExplorationGraph g = Drive({0, 1});  // 0 -> 1 -> 2
  EXPECT_TRUE(g.Visited(2));
  EXPECT_FALSE(g.Visited(3));
  EXPECT_TRUE(g.Explored(0));
  EXPECT_FALSE(g.Explored(4));
  // At 0 the diagonal (5 m) and edge 3 (4 m) are unexplored: shortest first.
  const std::vector<EdgeAtNode> open = g.UnexploredEdges(0);
  ASSERT_EQ(open.size(), 2u);
  EXPECT_EQ(open[0].edge, 3);
  EXPECT_EQ(open[1].edge, 4);
  EXPECT_EQ(g.Frontiers(), (std::vector<int>{0, 2}));
  EXPECT_EQ(g.OtherEnd(1, 2), 1);
  EXPECT_THROW(g.OtherEnd(4, 0), std::invalid_argument);  // not driven: its end is unknown
}

TEST(ExplorationGraph, ShortestRoutesMatchBruteForce) {
  const ExplorationGraph g = Drive({0, 1, 2, 3, 4});  // every edge
  // Brute force over simple paths.
  std::function<double(int, int, std::vector<bool>&)> best = [&](int from, int to,
                                                                 std::vector<bool>& seen) {
    if (from == to) return 0.0;
    double b = std::numeric_limits<double>::infinity();
    seen[from] = true;
    for (int e = 0; e < 5; ++e) {
      for (int s = 0; s < 2; ++s) {
        if (kEnds[e][s] != from || seen[kEnds[e][1 - s]]) continue;
        b = std::min(b, kLength[e] + best(kEnds[e][1 - s], to, seen));
      }
    }
    seen[from] = false;
    return b;
  };
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      std::vector<bool> seen(4, false);
      const std::optional<Route> r = g.ShortestRoute(a, b);
      ASSERT_TRUE(r.has_value());
      EXPECT_DOUBLE_EQ(r->length_m, best(a, b, seen)) << a << " -> " << b;
      // The edges chain from a to b.
      int node = a;
      double length = 0.0;
      for (int e : r->edges) {
        node = g.OtherEnd(e, node);
        length += kLength[e];
      }
      EXPECT_EQ(node, b);
      EXPECT_DOUBLE_EQ(length, r->length_m);
      EXPECT_DOUBLE_EQ(g.DistancesFrom(a).at(b), r->length_m);
    }
  }
}

TEST(ExplorationGraph, OnlyDrivenEdgesCarryRoutes) {
  const ExplorationGraph g = Drive({0});  // 0 -> 1 only
  EXPECT_FALSE(g.ShortestRoute(0, 2).has_value());
  EXPECT_EQ(g.ShortestRoute(1, 0)->edges, (std::vector<int>{0}));
  EXPECT_TRUE(g.ShortestRoute(1, 1)->edges.empty());
}

// With a building map the edges come with their far ends: an edge is a frontier while it leads
// to a place not yet visited, and one between two visited places carries routes undriven.
std::vector<EdgeAtNode> MappedEdgesAt(int node) {
  std::vector<EdgeAtNode> out = EdgesAt(node);
  for (EdgeAtNode& e : out) e.to = kEnds[e.edge][0] == node ? kEnds[e.edge][1] : kEnds[e.edge][0];
  return out;
}

TEST(ExplorationGraph, ABuildingMapTellsWhereEdgesLead) {
  ExplorationGraph g;
  g.Visit(0, MappedEdgesAt(0));
  EXPECT_EQ(g.UnexploredEdges(0).size(), 3u);  // 1, 3 and 2 not visited yet
  g.Visit(1, MappedEdgesAt(1));
  g.Drove(0, 0, 1);
  g.Visit(2, MappedEdgesAt(2));
  g.Drove(1, 1, 2);
  // The diagonal 0-2 was never driven but joins two visited places: no frontier, a route.
  EXPECT_TRUE(g.Explored(4));
  EXPECT_EQ(g.ShortestRoute(2, 0)->edges, (std::vector<int>{4}));
  EXPECT_DOUBLE_EQ(g.DistancesFrom(2).at(0), 5.0);
  // Only the edges to node 3 may lead somewhere new.
  EXPECT_EQ(g.Frontiers(), (std::vector<int>{0, 2}));
  ASSERT_EQ(g.UnexploredEdges(2).size(), 1u);
  EXPECT_EQ(g.UnexploredEdges(2).front().edge, 2);
  EXPECT_FALSE(g.Explored(2));
  EXPECT_EQ(g.OtherEnd(2, 2), 3);  // known from the map, though 3 is not visited
  EXPECT_THROW(g.OtherEnd(7, 2), std::invalid_argument);  // edge 7 unknown
  g.Visit(3, MappedEdgesAt(3));
  EXPECT_TRUE(g.Frontiers().empty());
  // Without the map the same visits leave the undriven edges open.
  const ExplorationGraph driven = Drive({0, 1});
  EXPECT_FALSE(driven.Explored(4));
  EXPECT_EQ(driven.Frontiers(), (std::vector<int>{0, 2}));
  EXPECT_EQ(driven.UnexploredEdges(0).size(), 2u);
}

TEST(ExplorationGraph, RefusesWhatContradictsItself) {
  ExplorationGraph g;
  g.Visit(0, EdgesAt(0));
  EXPECT_THROW(g.Visit(0, EdgesAt(1)), std::invalid_argument);  // other edges at a second visit
  g.Visit(1, EdgesAt(1));
  EXPECT_THROW(g.Drove(2, 0, 1), std::invalid_argument);        // edge 2 does not leave node 0
  EXPECT_THROW(g.Drove(0, 0, 5), std::invalid_argument);        // node 5 not visited
  EXPECT_THROW(g.Visit(7, {{9, 0.0}}), std::invalid_argument);  // no length
}

// The spacing is the mean over visited places of their shortest edge: a long diagonal does not
// change it (a complete graph has the spacing of its planar subgraph), the mean edge would.
TEST(ExplorationGraph, SpacingIsTheMeanShortestEdgeOfTheVisitedPlaces) {
  EXPECT_EQ(ExplorationGraph().Spacing(), 0.0);
  ExplorationGraph g = Drive({});
  EXPECT_DOUBLE_EQ(g.Spacing(), 3.0);  // node 0: edges 3, 4, 5
  g = Drive({0, 1});                   // nodes 0, 1 (3, 4), 2 (4, 3, 5)
  EXPECT_DOUBLE_EQ(g.Spacing(), 3.0);
  g = Drive({0, 1, 2});  // node 3 (3, 4)
  EXPECT_DOUBLE_EQ(g.Spacing(), 3.0);
  ExplorationGraph wide;
  wide.Visit(0, {{0, 3.0}, {4, 5.0}});
  wide.Visit(1, {{0, 3.0}, {1, 4.0}});
  wide.Drove(0, 0, 1);
  wide.Visit(2, {{1, 4.0}, {4, 5.0}});
  wide.Drove(1, 1, 2);
  EXPECT_DOUBLE_EQ(wide.Spacing(), (3.0 + 3.0 + 4.0) / 3.0);
}

}  // namespace
}  // namespace camnet
