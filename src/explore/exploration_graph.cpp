#include "camnet/explore/exploration_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <tuple>

namespace camnet {

void ExplorationGraph::Visit(int node, const std::vector<EdgeAtNode>& edges) {
  std::vector<EdgeAtNode> sorted = edges;
  std::sort(sorted.begin(), sorted.end(),
            [](const EdgeAtNode& a, const EdgeAtNode& b) { return a.edge < b.edge; });
  for (const EdgeAtNode& e : sorted) {
    if (!(e.length_m > 0.0)) {
      throw std::invalid_argument("ExplorationGraph: edge " + std::to_string(e.edge) + " at node " +
                                  std::to_string(node) + " has no positive length");
    }
  }
  const auto it = edges_at_.find(node);
  if (it != edges_at_.end()) {
    const bool same =
        it->second.size() == sorted.size() &&
        std::equal(sorted.begin(), sorted.end(), it->second.begin(),
                   [](const EdgeAtNode& a, const EdgeAtNode& b) {
                     return a.edge == b.edge && a.length_m == b.length_m && a.to == b.to;
                   });
    if (!same) {
      throw std::invalid_argument("ExplorationGraph: node " + std::to_string(node) +
                                  " shows other edges than at its first visit");
    }
    return;
  }
  edges_at_[node] = sorted;
  for (const EdgeAtNode& e : sorted) {
    length_[e.edge] = e.length_m;
    if (e.to >= 0) ends_[e.edge] = {std::min(node, e.to), std::max(node, e.to)};
  }
}

bool ExplorationGraph::Explored(int edge) const {
  const auto it = ends_.find(edge);
  return it != ends_.end() && Visited(it->second.first) && Visited(it->second.second);
}

void ExplorationGraph::Drove(int edge, int from, int to) {
  const auto it = edges_at_.find(from);
  if (it == edges_at_.end() || !Visited(to)) {
    throw std::invalid_argument("ExplorationGraph::Drove: both ends must be visited");
  }
  const bool leaves = std::any_of(it->second.begin(), it->second.end(),
                                  [&](const EdgeAtNode& e) { return e.edge == edge; });
  if (!leaves) {
    throw std::invalid_argument("ExplorationGraph::Drove: edge " + std::to_string(edge) +
                                " does not leave node " + std::to_string(from));
  }
  ends_[edge] = {std::min(from, to), std::max(from, to)};
}

std::vector<int> ExplorationGraph::VisitedNodes() const {
  std::vector<int> nodes;
  for (const auto& [node, edges] : edges_at_) nodes.push_back(node);
  return nodes;
}

std::vector<EdgeAtNode> ExplorationGraph::UnexploredEdges(int node) const {
  std::vector<EdgeAtNode> out;
  const auto it = edges_at_.find(node);
  if (it == edges_at_.end()) return out;
  for (const EdgeAtNode& e : it->second) {
    if (!Explored(e.edge)) out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const EdgeAtNode& a, const EdgeAtNode& b) {
    return std::tie(a.length_m, a.edge) < std::tie(b.length_m, b.edge);
  });
  return out;
}

std::vector<EdgeAtNode> ExplorationGraph::EdgesAt(int node) const {
  const auto it = edges_at_.find(node);
  return it == edges_at_.end() ? std::vector<EdgeAtNode>{} : it->second;
}

std::vector<int> ExplorationGraph::Frontiers() const {
  std::vector<int> out;
  for (const auto& [node, edges] : edges_at_) {
    if (!UnexploredEdges(node).empty()) out.push_back(node);
  }
  return out;
}

int ExplorationGraph::OtherEnd(int edge, int node) const {
  const auto it = ends_.find(edge);
  if (it == ends_.end()) {
    throw std::invalid_argument("ExplorationGraph: edge " + std::to_string(edge) +
                                " leads to an unknown node");
  }
  return it->second.first == node ? it->second.second : it->second.first;
}

double ExplorationGraph::Length(int edge) const {
  const auto it = length_.find(edge);
  if (it == length_.end()) {
    throw std::invalid_argument("ExplorationGraph: edge " + std::to_string(edge) + " is unknown");
  }
  return it->second;
}

std::map<int, double> ExplorationGraph::DistancesFrom(int node) const {
  std::map<int, double> dist;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[node] = 0.0;
  queue.push({0.0, node});
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist.at(v)) continue;
    const auto it = edges_at_.find(v);
    if (it == edges_at_.end()) continue;
    for (const EdgeAtNode& e : it->second) {
      if (!Explored(e.edge)) continue;
      const int w = OtherEnd(e.edge, v);
      const double nd = d + e.length_m;
      const auto known = dist.find(w);
      if (known == dist.end() || nd < known->second) {
        dist[w] = nd;
        queue.push({nd, w});
      }
    }
  }
  return dist;
}

std::optional<Route> ExplorationGraph::ShortestRoute(int from, int to) const {
  // Dijkstra from `to`, then walk from `from` along the edge to the neighbour closest to `to`
  // (smallest id among ties): a deterministic shortest route.
  const std::map<int, double> dist = DistancesFrom(to);
  if (dist.count(from) == 0) return std::nullopt;
  Route route;
  route.from = from;
  route.to = to;
  int v = from;
  constexpr double kTie = 1e-9;
  while (v != to) {
    int best_edge = -1, best_node = -1;
    double best = std::numeric_limits<double>::infinity();
    for (const EdgeAtNode& e : edges_at_.at(v)) {
      if (!Explored(e.edge)) continue;
      const int w = OtherEnd(e.edge, v);
      const auto d = dist.find(w);
      if (d == dist.end()) continue;
      const double via = e.length_m + d->second;
      if (via < best - kTie || (via < best + kTie && e.edge < best_edge)) {
        best = via;
        best_edge = e.edge;
        best_node = w;
      }
    }
    route.edges.push_back(best_edge);
    route.length_m += edges_at_.at(v).empty() ? 0.0 : Length(best_edge);
    v = best_node;
  }
  return route;
}

double ExplorationGraph::Spacing() const {
  double sum = 0.0;
  int count = 0;
  for (const auto& [node, edges] : edges_at_) {
    double shortest = std::numeric_limits<double>::infinity();
    for (const EdgeAtNode& e : edges) shortest = std::min(shortest, e.length_m);
    if (std::isfinite(shortest)) {
      sum += shortest;
      ++count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}

}  // namespace camnet
