#pragma once
// The world an exploration runs in, as the simulator knows it (docs/exploration.md): the graph
// of places the robot can drive between (with the path of every edge), the cameras watching
// each place, and where the robot starts (in view of its first camera). The explorer never
// sees this: it gets the edges at the node it is at, and the session's map.
//
// From a scenario (camnet/sim/scenario.h):
//   - random_graph and floor_plan worlds: their camera graph; camera i watches node i; the
//     robot starts at node 0 facing its first route leg;
//   - waypoints worlds (the office): the route's places where cameras are calibrated (each
//     camera's calibration station on the first lap) joined in route order into a cycle, the
//     edges following the route; the robot starts at the first camera's station.

#include <map>
#include <vector>

#include "camnet/geometry/pose2.h"
#include "camnet/sim/scenario.h"
#include "camnet/world/camera_graph.h"

namespace camnet {

struct ExplorationWorld {
  Scenario scenario;                                // cameras, floor plan, simulator options
  CameraGraph graph;                                // the places and the paths between them
  std::map<int, std::vector<int>> cameras_at_node;  // camera ids watching each node
  int start_node = 0;
  Pose2 start;  // the robot's pose at the start node
};

// Throws std::invalid_argument for a scenario with no graph and no route through its cameras.
ExplorationWorld MakeExplorationWorld(const Scenario& scenario);

}  // namespace camnet
