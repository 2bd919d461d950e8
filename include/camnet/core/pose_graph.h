#pragma once
// A pose graph as plain data: vertices with their poses, relative-pose edges with their
// information matrices, and the vertices held fixed. camnet/io/g2o.h reads and writes it in
// g2o's text format (where the conventions of the information matrices are stated); the
// pose-graph optimizer (camnet/estimation/smoother/pose_graph_optimizer.h) solves it.

#include <map>
#include <set>
#include <variant>
#include <vector>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

struct PoseGraph2dEdge {
  int from = 0;
  int to = 0;
  Pose2 T_from_to;                      // measured pose of `to` in `from`
  Mat3 information = Mat3::Identity();  // g2o order (x, y, theta), symmetric
  int line = 0;                         // 1-based line in the source file (0 when built in code)
};

struct PoseGraph2d {
  std::map<int, Pose2> poses;  // vertex id -> T_world_vertex
  std::vector<PoseGraph2dEdge> edges;
  std::set<int> fixed;  // FIX lines
  bool has_vertex_estimates = true;
};

struct PoseGraph3dEdge {
  int from = 0;
  int to = 0;
  Pose3 T_from_to = Pose3::Identity();
  Mat6 information = Mat6::Identity();  // g2o order (x, y, z, qx, qy, qz), symmetric
  int line = 0;
};

struct PoseGraph3d {
  std::map<int, Pose3> poses;
  std::vector<PoseGraph3dEdge> edges;
  std::set<int> fixed;
  bool has_vertex_estimates = true;
};

using PoseGraph = std::variant<PoseGraph2d, PoseGraph3d>;

}  // namespace camnet
