#pragma once
// Abstract camera networks for the exploration experiments: N camera nodes on
// the floor joined by edges the robot can drive; an edge's length is the
// travel distance. Uniform planar graphs come from the Delaunay triangulation
// of random points (cv::Subdiv2D), and complete graphs join every pair.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace camnet {

struct GraphEdge {
  int a = 0;
  int b = 0;
  double length = 0.0;                // travel distance, m
  std::vector<Eigen::Vector2d> path;  // a -> b polyline (endpoints included)
};

struct CameraGraph {
  std::vector<Eigen::Vector2d> nodes;  // floor positions, m
  std::vector<GraphEdge> edges;

  // Indices into edges touching `node`.
  std::vector<int> EdgesOf(int node) const;
  bool IsConnected() const;
  // Node sequence of a shortest path (Dijkstra on edge lengths), from and to
  // included; empty if unreachable. Throws std::out_of_range for bad ids.
  std::vector<int> ShortestPath(int from, int to) const;
  // The polyline driven along the node sequence (edge paths concatenated,
  // reversed where walked b -> a). Throws std::invalid_argument if two
  // consecutive nodes are not joined by an edge.
  std::vector<Eigen::Vector2d> Polyline(const std::vector<int>& node_sequence) const;
};

// `count` points uniform in [0, extent.x] x [0, extent.y], at least
// `min_spacing` apart (rejection sampling; throws std::runtime_error if they
// do not fit).
std::vector<Eigen::Vector2d> RandomNodes(int count, const Eigen::Vector2d& extent,
                                         double min_spacing, std::uint64_t seed);

// Delaunay edges of the nodes, straight paths. Fully connected for >= 2 nodes.
CameraGraph DelaunayGraph(const std::vector<Eigen::Vector2d>& nodes);
// Every pair joined by a straight edge.
CameraGraph CompleteGraph(const std::vector<Eigen::Vector2d>& nodes);

}  // namespace camnet
