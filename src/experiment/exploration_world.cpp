#include "camnet/experiment/exploration_world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"
#include "camnet/world/grid_planner.h"
#include "camnet/world/motion.h"

namespace camnet {
namespace {

// The office-like worlds: a cycle of calibration stations along the route.
ExplorationWorld RouteWorld(const Scenario& scenario) {
  ExplorationWorld world;
  world.scenario = scenario;
  const TargetModel target = LoadTarget(scenario.target_config);
  const auto [lo, hi] = target.ExtentInRobot();
  const std::vector<Pose2> steps =
      StepsThroughWaypoints(scenario.start, scenario.lap, scenario.options.motion.step_length_m);
  std::vector<Pose2> poses;
  Pose2 pose = scenario.start;
  for (const Pose2& step : steps) {
    pose = Compose(pose, step);
    poses.push_back(pose);
  }
  std::map<int, std::vector<int>> at_step;
  for (const WorldCamera& camera : scenario.cameras) {
    const int station = CalibrationStation(camera, poses, 0.5 * (lo.z() + hi.z()));
    if (station < 0) {
      throw std::invalid_argument("scenario '" + scenario.name + "': camera " +
                                  std::to_string(camera.id) + " never sees the route");
    }
    at_step[station].push_back(camera.id);
  }
  if (at_step.size() < 2) {
    throw std::invalid_argument("scenario '" + scenario.name +
                                "': an exploration needs at least two camera stations");
  }
  // Nodes in route order; edge i joins node i to node i + 1 (the last back to the first) along
  // the route's step positions.
  std::vector<int> station_steps;
  for (const auto& [step, cams] : at_step) {
    world.cameras_at_node[static_cast<int>(station_steps.size())] = cams;
    station_steps.push_back(step);
    world.graph.nodes.push_back(Eigen::Vector2d(poses[step].x, poses[step].y));
  }
  const int n = static_cast<int>(station_steps.size());
  const int total = static_cast<int>(poses.size());
  for (int i = 0; i < n; ++i) {
    GraphEdge edge;
    edge.a = i;
    edge.b = (i + 1) % n;
    const int begin = station_steps[i];
    const int end = i + 1 < n ? station_steps[i + 1] : station_steps[0] + total;
    for (int k = begin; k <= end; ++k) {
      const Pose2& p = poses[k % total];
      edge.path.push_back(Eigen::Vector2d(p.x, p.y));
    }
    edge.length = PolylineLength(edge.path);
    world.graph.edges.push_back(edge);
  }
  world.start_node = 0;
  world.start = poses[station_steps[0]];
  return world;
}

}  // namespace

ExplorationWorld MakeExplorationWorld(const Scenario& scenario) {
  if (!scenario.graph) return RouteWorld(scenario);
  ExplorationWorld world;
  world.scenario = scenario;
  world.graph = *scenario.graph;
  for (const WorldCamera& camera : scenario.cameras) {
    if (camera.id < 0 || camera.id >= static_cast<int>(world.graph.nodes.size())) {
      throw std::invalid_argument("scenario '" + scenario.name + "': camera " +
                                  std::to_string(camera.id) + " has no node");
    }
    world.cameras_at_node[camera.id].push_back(camera.id);
  }
  world.start_node = 0;
  world.start = scenario.start;  // at node 0, facing its first route leg
  return world;
}

}  // namespace camnet
