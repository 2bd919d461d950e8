#include "camnet/world/camera_graph.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

namespace camnet {

std::vector<int> CameraGraph::EdgesOf(int node) const {
  std::vector<int> out;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (edges[e].a == node || edges[e].b == node) out.push_back(static_cast<int>(e));
  }
  return out;
}

bool CameraGraph::IsConnected() const {
  if (nodes.empty()) return true;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (ShortestPath(0, static_cast<int>(i)).empty()) return false;
  }
  return true;
}

std::vector<int> CameraGraph::ShortestPath(int from, int to) const {
  const int n = static_cast<int>(nodes.size());
  if (from < 0 || from >= n || to < 0 || to >= n) {
    throw std::out_of_range("CameraGraph::ShortestPath: node id out of range");
  }
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[from] = 0.0;
  open.push({0.0, from});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (u == to) break;
    for (int e : EdgesOf(u)) {
      const int v = edges[e].a == u ? edges[e].b : edges[e].a;
      if (d + edges[e].length < dist[v]) {
        dist[v] = d + edges[e].length;
        parent[v] = u;
        open.push({dist[v], v});
      }
    }
  }
  if (!std::isfinite(dist[to])) return {};
  std::vector<int> path;
  for (int v = to; v >= 0; v = parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Eigen::Vector2d> CameraGraph::Polyline(const std::vector<int>& node_sequence) const {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < node_sequence.size(); ++i) {
    const int u = node_sequence[i];
    if (i == 0) {
      out.push_back(nodes.at(u));
      continue;
    }
    const int prev = node_sequence[i - 1];
    const GraphEdge* edge = nullptr;
    for (const GraphEdge& e : edges) {
      if ((e.a == prev && e.b == u) || (e.a == u && e.b == prev)) edge = &e;
    }
    if (edge == nullptr) {
      throw std::invalid_argument("CameraGraph::Polyline: nodes " + std::to_string(prev) + " and " +
                                  std::to_string(u) + " are not joined");
    }
    std::vector<Eigen::Vector2d> leg =
        edge->path.empty() ? std::vector<Eigen::Vector2d>{nodes[edge->a], nodes[edge->b]}
                           : edge->path;
    if (edge->a != prev) std::reverse(leg.begin(), leg.end());
    out.insert(out.end(), leg.begin() + 1, leg.end());
  }
  return out;
}

std::vector<Eigen::Vector2d> RandomNodes(int count, const Eigen::Vector2d& extent,
                                         double min_spacing, std::uint64_t seed) {
  if (count < 0) throw std::invalid_argument("RandomNodes: count must be >= 0");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, extent.x());
  std::uniform_real_distribution<double> uy(0.0, extent.y());
  std::vector<Eigen::Vector2d> nodes;
  const int max_attempts = 1000 * std::max(count, 1);
  for (int attempt = 0; attempt < max_attempts && static_cast<int>(nodes.size()) < count;
       ++attempt) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const bool clear = std::all_of(nodes.begin(), nodes.end(), [&](const Eigen::Vector2d& q) {
      return (p - q).norm() >= min_spacing;
    });
    if (clear) nodes.push_back(p);
  }
  if (static_cast<int>(nodes.size()) < count) {
    throw std::runtime_error("RandomNodes: cannot fit " + std::to_string(count) + " nodes " +
                             std::to_string(min_spacing) + " m apart in the extent");
  }
  return nodes;
}

CameraGraph DelaunayGraph(const std::vector<Eigen::Vector2d>& nodes) {
  CameraGraph graph;
  graph.nodes = nodes;
  if (nodes.size() < 2) return graph;
  Eigen::Vector2d lo = nodes.front(), hi = nodes.front();
  for (const Eigen::Vector2d& p : nodes) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Subdiv2D puts three virtual vertices about 3x the rectangle's size away;
  // close ones cut off nearly collinear hull edges, so the rectangle is made
  // much larger than the points' extent.
  const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1.0});
  const Eigen::Vector2d mid = (lo + hi) / 2;
  const int half = static_cast<int>(std::ceil(50.0 * span));
  const cv::Rect rect(static_cast<int>(std::floor(mid.x())) - half,
                      static_cast<int>(std::floor(mid.y())) - half, 2 * half, 2 * half);
  cv::Subdiv2D subdiv(rect);
  // Vertices are matched back to nodes by their (float) coordinates: the
  // edge list names points, and the outer virtual vertices match no node.
  std::map<std::pair<float, float>, int> node_at;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const cv::Point2f p(static_cast<float>(nodes[i].x()), static_cast<float>(nodes[i].y()));
    if (!node_at.emplace(std::make_pair(p.x, p.y), static_cast<int>(i)).second) {
      throw std::invalid_argument("DelaunayGraph: nodes " + std::to_string(node_at[{p.x, p.y}]) +
                                  " and " + std::to_string(i) + " coincide");
    }
    subdiv.insert(p);
  }
  std::vector<cv::Vec4f> edge_list;
  subdiv.getEdgeList(edge_list);
  std::set<std::pair<int, int>> seen;
  for (const cv::Vec4f& e : edge_list) {
    const auto a = node_at.find({e[0], e[1]});
    const auto b = node_at.find({e[2], e[3]});
    if (a == node_at.end() || b == node_at.end() || a->second == b->second) continue;
    const auto key = std::minmax(a->second, b->second);
    if (!seen.insert(key).second) continue;
    graph.edges.push_back(GraphEdge{key.first,
                                    key.second,
                                    (nodes[key.first] - nodes[key.second]).norm(),
                                    {nodes[key.first], nodes[key.second]}});
  }
  // Sort so the edge order depends on the node positions only.
  std::sort(graph.edges.begin(), graph.edges.end(), [](const GraphEdge& x, const GraphEdge& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  return graph;
}

CameraGraph CompleteGraph(const std::vector<Eigen::Vector2d>& nodes) {
  CameraGraph graph;
  graph.nodes = nodes;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (std::size_t j = i + 1; j < nodes.size(); ++j) {
      graph.edges.push_back(GraphEdge{static_cast<int>(i),
                                      static_cast<int>(j),
                                      (nodes[i] - nodes[j]).norm(),
                                      {nodes[i], nodes[j]}});
    }
  }
  return graph;
}

}  // namespace camnet
