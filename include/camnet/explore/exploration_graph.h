#pragma once
// What the robot knows of its environment's traversable structure (docs/exploration.md): the
// places (nodes) it has been to; at each, the edges that leave it (a corridor, a door: an id and
// the distance along it, as a building map or the robot's own sensing gives them); and, once an
// edge has been driven, where it leads. Where the cameras are is not in it: the robot learns of
// a camera when the mapping session maps one, at the node where it was first seen.

#include <map>
#include <optional>
#include <set>
#include <vector>

namespace camnet {

// An edge as seen from the node it leaves.
struct EdgeAtNode {
  int edge = 0;
  double length_m = 0.0;  // travel distance along it
  // The node it leads to when a building map tells (-1: unknown until driven).
  int to = -1;
};

// A way through known edges: the edges to drive in order, from `from` to `to`.
struct Route {
  int from = 0;
  int to = 0;
  std::vector<int> edges;
  double length_m = 0.0;
};

class ExplorationGraph {
 public:
  // The robot is at `node` and sees `edges` leaving it. A node's edges are learned once; later
  // visits must report the same set (std::invalid_argument otherwise).
  void Visit(int node, const std::vector<EdgeAtNode>& edges);
  // The robot drove `edge` from `from` to `to` (both visited). Throws std::invalid_argument for
  // an edge that does not leave `from`.
  void Drove(int edge, int from, int to);

  bool Visited(int node) const { return edges_at_.count(node) != 0; }
  std::vector<int> VisitedNodes() const;  // ascending
  // Known to join two visited places (driven, or given by a building map with both ends
  // visited): an edge that can lead nowhere new.
  bool Explored(int edge) const;
  // The edges leaving a visited node that may lead somewhere new (not Explored), shortest
  // first (then by id).
  std::vector<EdgeAtNode> UnexploredEdges(int node) const;
  // Every edge leaving a visited node (empty for a node not visited), by id.
  std::vector<EdgeAtNode> EdgesAt(int node) const;
  // Nodes with unexplored edges (frontiers), ascending.
  std::vector<int> Frontiers() const;
  // The other end of an explored edge.
  int OtherEnd(int edge, int node) const;
  double Length(int edge) const;
  // The places' spacing: the mean over visited places of their shortest edge (0 when none).
  // For places of uniform density it is proportional to 1 / sqrt(density), whatever the edges
  // (a complete graph's mean edge is instead the mean distance between any two places).
  double Spacing() const;

  // Shortest distances over explored edges from `node` to every node it reaches (Dijkstra).
  std::map<int, double> DistancesFrom(int node) const;
  // The shortest route over explored edges (ties broken by node id, so deterministic);
  // nullopt when `to` cannot be reached. An empty route when from == to.
  std::optional<Route> ShortestRoute(int from, int to) const;

 private:
  std::map<int, std::vector<EdgeAtNode>> edges_at_;  // visited node -> edges leaving it
  std::map<int, std::pair<int, int>> ends_;          // edge with known ends -> (a, b)
  std::map<int, double> length_;                     // every edge seen
};

}  // namespace camnet
