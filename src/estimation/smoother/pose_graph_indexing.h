#pragma once
// Dense indices 0..n-1 for a pose graph's vertex ids (ascending id order), its edges as index
// pairs, and the checks every initializer and the optimizer need: no missing vertex, one
// connected component.

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace camnet {

struct IndexedGraph {
  std::vector<int> ids;                    // index -> vertex id, ascending
  std::map<int, int> index;                // vertex id -> index
  std::vector<std::pair<int, int>> edges;  // (from, to) as indices, in the graph's edge order
  int anchor = 0;                          // index of the anchor vertex
};

// Throws std::invalid_argument for an empty graph or an edge naming a missing vertex.
template <typename Graph>
IndexedGraph IndexGraph(const Graph& graph) {
  if (graph.poses.empty()) throw std::invalid_argument("pose graph has no vertex");
  IndexedGraph g;
  for (const auto& [id, pose] : graph.poses) {
    g.index[id] = static_cast<int>(g.ids.size());
    g.ids.push_back(id);
  }
  for (const auto& edge : graph.edges) {
    const auto from = g.index.find(edge.from);
    const auto to = g.index.find(edge.to);
    if (from == g.index.end() || to == g.index.end()) {
      throw std::invalid_argument("pose graph: edge " + std::to_string(edge.from) + " -> " +
                                  std::to_string(edge.to) + " names a missing vertex");
    }
    g.edges.emplace_back(from->second, to->second);
  }
  // The anchor is the lowest fixed vertex, else the lowest id.
  g.anchor = 0;
  for (int id : graph.fixed) {
    const auto it = g.index.find(id);
    if (it != g.index.end()) {
      g.anchor = it->second;
      break;
    }
  }
  return g;
}

// Throws std::invalid_argument naming the first vertex the anchor cannot reach.
void CheckConnected(const IndexedGraph& graph);

}  // namespace camnet
