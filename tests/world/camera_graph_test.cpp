// Random camera graphs: the Delaunay graph against the empty-circumcircle
// definition checked by brute force, complete graphs, and shortest paths
// against Floyd-Warshall.

#include "camnet/world/camera_graph.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <set>

namespace camnet {
namespace {

// True when d lies strictly inside the circumcircle of a, b, c.
bool InCircumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  Eigen::Matrix3d m;
  m << a.x() - d.x(), a.y() - d.y(), (a - d).squaredNorm(),  //
      b.x() - d.x(), b.y() - d.y(), (b - d).squaredNorm(),   //
      c.x() - d.x(), c.y() - d.y(), (c - d).squaredNorm();
  const double orient = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  return m.determinant() * (orient > 0 ? 1 : -1) > 1e-9;
}

// Brute-force Delaunay edges: a pair is an edge when some third point makes
// a triangle with it whose circumcircle holds no other point (general
// position: random points).
std::set<std::pair<int, int>> BruteForceDelaunay(const std::vector<Eigen::Vector2d>& p) {
  std::set<std::pair<int, int>> edges;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        bool empty = true;
        for (int m = 0; m < n && empty; ++m) {
          if (m != i && m != j && m != k && InCircumcircle(p[i], p[j], p[k], p[m])) empty = false;
        }
        if (empty) {
          edges.insert({i, j});
          edges.insert({i, k});
          edges.insert({j, k});
        }
      }
    }
  }
  return edges;
}

// Vertices of the convex hull (Andrew's monotone chain, collinear points excluded).
int HullSize(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  return static_cast<int>(k) - 1;
}

TEST(CameraGraph, RandomNodesKeepTheirSpacing) {
  const auto nodes = RandomNodes(30, Eigen::Vector2d(50, 40), 4.0, 9);
  ASSERT_EQ(nodes.size(), 30u);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_GE(nodes[i].x(), 0.0);
    EXPECT_LE(nodes[i].y(), 40.0);
    for (std::size_t j = i + 1; j < nodes.size(); ++j) EXPECT_GE((nodes[i] - nodes[j]).norm(), 4.0);
  }
  EXPECT_EQ(RandomNodes(30, Eigen::Vector2d(50, 40), 4.0, 9), nodes) << "seeded";
  EXPECT_THROW(RandomNodes(100, Eigen::Vector2d(10, 10), 5.0, 1), std::runtime_error);
}

TEST(CameraGraph, DelaunayMatchesTheEmptyCircleDefinition) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto nodes = RandomNodes(25, Eigen::Vector2d(40, 30), 2.0, seed);
    const CameraGraph graph = DelaunayGraph(nodes);
    std::set<std::pair<int, int>> edges;
    for (const GraphEdge& e : graph.edges) {
      EXPECT_LT(e.a, e.b);
      EXPECT_NEAR(e.length, (nodes[e.a] - nodes[e.b]).norm(), 1e-12);
      edges.insert({e.a, e.b});
    }
    // Every edge lies on an empty-circumcircle triangle (it is a Delaunay
    // edge), and there are exactly 3n - 3 - h of them (h hull vertices), as
    // many as any triangulation has: so the edges form a full Delaunay
    // triangulation. (Comparing edge sets directly would fail on nearly
    // cocircular quadruples, where either diagonal is Delaunay.)
    const std::set<std::pair<int, int>> candidates = BruteForceDelaunay(nodes);
    for (const auto& e : edges) {
      EXPECT_EQ(candidates.count(e), 1u)
          << "edge " << e.first << "-" << e.second << " seed " << seed;
    }
    const int n = static_cast<int>(nodes.size());
    EXPECT_EQ(static_cast<int>(edges.size()), 3 * n - 3 - HullSize(nodes)) << "seed " << seed;
    EXPECT_TRUE(graph.IsConnected());
    EXPECT_LE(graph.edges.size(), 3 * nodes.size() - 6) << "planar";
  }
}

TEST(CameraGraph, CompleteGraphJoinsEveryPair) {
  const auto nodes = RandomNodes(7, Eigen::Vector2d(20, 20), 1.0, 4);
  const CameraGraph graph = CompleteGraph(nodes);
  EXPECT_EQ(graph.edges.size(), 21u);
  EXPECT_TRUE(graph.IsConnected());
  // With straight edges the direct edge is always a shortest path.
  EXPECT_EQ(graph.ShortestPath(2, 5), (std::vector<int>{2, 5}));
}

TEST(CameraGraph, ShortestPathsMatchFloydWarshall) {
  const auto nodes = RandomNodes(20, Eigen::Vector2d(40, 40), 3.0, 12);
  const CameraGraph graph = DelaunayGraph(nodes);
  const int n = static_cast<int>(nodes.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, inf));
  for (int i = 0; i < n; ++i) d[i][i] = 0;
  for (const GraphEdge& e : graph.edges) d[e.a][e.b] = d[e.b][e.a] = e.length;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
    }
  }
  for (int i = 0; i < n; i += 3) {
    for (int j = 0; j < n; j += 2) {
      const std::vector<int> path = graph.ShortestPath(i, j);
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(path.front(), i);
      EXPECT_EQ(path.back(), j);
      double length = 0;
      for (std::size_t k = 1; k < path.size(); ++k)
        length += (nodes[path[k]] - nodes[path[k - 1]]).norm();
      EXPECT_NEAR(length, d[i][j], 1e-9);
    }
  }
  const std::vector<Eigen::Vector2d> line = graph.Polyline(graph.ShortestPath(0, n - 1));
  EXPECT_EQ(line.front(), nodes[0]);
  EXPECT_EQ(line.back(), nodes[n - 1]);
  EXPECT_THROW(graph.ShortestPath(0, n), std::out_of_range);
}

}  // namespace
}  // namespace camnet
