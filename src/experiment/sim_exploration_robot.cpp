#include "camnet/experiment/sim_exploration_robot.h"

#include <algorithm>
#include <stdexcept>

#include "camnet/target/target_config.h"

namespace camnet {

SimExplorationRobot::SimExplorationRobot(const ExplorationWorld& world, std::uint64_t seed,
                                         bool building_map)
    : world_(&world), node_(world.start_node), building_map_(building_map) {
  const TargetModel target = LoadTarget(world.scenario.target_config);
  simulator_ = std::make_unique<Simulator>(world.scenario.cameras, target, world.scenario.options,
                                           world.start, seed, world.scenario.floor_plan);
}

int SimExplorationRobot::NetworkSize() const {
  return static_cast<int>(world_->scenario.cameras.size());
}

std::vector<EdgeAtNode> SimExplorationRobot::EdgesHere() const {
  std::vector<EdgeAtNode> edges;
  for (int e : world_->graph.EdgesOf(node_)) {
    const GraphEdge& edge = world_->graph.edges[e];
    const int to = edge.a == node_ ? edge.b : edge.a;
    edges.push_back(EdgeAtNode{e, edge.length, building_map_ ? to : -1});
  }
  return edges;
}

int SimExplorationRobot::Drive(int edge, MappingSession& session) {
  const std::vector<int> here = world_->graph.EdgesOf(node_);
  if (edge < 0 || std::find(here.begin(), here.end(), edge) == here.end()) {
    throw std::invalid_argument("SimExplorationRobot::Drive: edge " + std::to_string(edge) +
                                " does not leave node " + std::to_string(node_));
  }
  const GraphEdge& e = world_->graph.edges[edge];
  std::vector<Eigen::Vector2d> path = e.path;
  if (path.empty()) path = {world_->graph.nodes[e.a], world_->graph.nodes[e.b]};
  const int to = e.a == node_ ? e.b : e.a;
  if (e.a != node_) std::reverse(path.begin(), path.end());
  path.erase(path.begin());  // the robot is at the first point
  simulator_->DriveThrough(path);
  node_ = to;
  Flush(session);
  return node_;
}

bool SimExplorationRobot::CalibrateHere(MappingSession& session, std::string* why) {
  const auto it = world_->cameras_at_node.find(node_);
  bool any = false;
  if (it == world_->cameras_at_node.end()) return false;
  for (int cam : it->second) {
    if (simulator_->IsCalibrated(cam)) continue;
    try {
      simulator_->Calibrate(cam);
      any = true;
    } catch (const std::runtime_error& e) {
      if (why != nullptr) *why = e.what();
    }
    Flush(session);
  }
  return any;
}

void SimExplorationRobot::DriveThrough(const std::vector<Eigen::Vector2d>& waypoints,
                                       MappingSession& session) {
  simulator_->DriveThrough(waypoints);
  node_ = -1;
  Flush(session);
}

void SimExplorationRobot::Flush(MappingSession& session) {
  const std::vector<OdometryRecord>& odometry = simulator_->odometry();
  const std::vector<ImageObservation>& observations = simulator_->observations();
  // Time order, odometry first at equal times (a detection belongs to the pose after it).
  while (next_odometry_ < odometry.size() || next_observation_ < observations.size()) {
    const bool odometry_next =
        next_observation_ >= observations.size() ||
        (next_odometry_ < odometry.size() &&
         odometry[next_odometry_].t_ns <= observations[next_observation_].t_ns);
    if (odometry_next) {
      session.AddOdometry(odometry[next_odometry_++]);
    } else {
      session.AddDetections(observations[next_observation_++]);
    }
  }
}

Dataset SimExplorationRobot::Truth() const {
  return simulator_->MakeDataset(world_->scenario.name, world_->scenario.target_config);
}

}  // namespace camnet
