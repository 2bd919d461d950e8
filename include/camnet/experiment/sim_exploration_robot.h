#pragma once
// The simulated robot of an exploration (camnet/explore/exploration_robot.h): drives the
// world's edges in the simulator (true motion as commanded, odometry with the model's noise),
// performs the calibration manoeuvre in front of the cameras of a place, and hands every
// odometry record and detection the simulator produced to the session, in time order. The
// explorer gets the edges at the node and these events, nothing of the simulator's truth.

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "camnet/experiment/exploration_world.h"
#include "camnet/explore/exploration_robot.h"
#include "camnet/sim/simulator.h"

namespace camnet {

class SimExplorationRobot final : public ExplorationRobot {
 public:
  // `world` must outlive the robot. `seed` draws the odometry and corner noise.
  // With `building_map` the robot knows where every edge leads (a building's map of its
  // corridors, without the cameras); without, an edge's far end is learned by driving it.
  SimExplorationRobot(const ExplorationWorld& world, std::uint64_t seed, bool building_map = false);

  int Node() const override { return node_; }
  std::vector<EdgeAtNode> EdgesHere() const override;
  int Drive(int edge, MappingSession& session) override;
  bool CalibrateHere(MappingSession& session, std::string* why) override;
  double DistanceDriven() const override { return simulator_->distance_m(); }
  int NetworkSize() const override;

  // Drives through `waypoints` (world coordinates; the navigation test after a mapping), feeding
  // the session. The robot is then at no node.
  void DriveThrough(const std::vector<Eigen::Vector2d>& waypoints, MappingSession& session);

  // Hands the events since the last call to the session (the constructor's first odometry
  // record included). Drive and CalibrateHere call it.
  void Flush(MappingSession& session);

  // The run so far as a dataset with ground truth, for scoring.
  Dataset Truth() const;
  const Simulator& simulator() const { return *simulator_; }

 private:
  const ExplorationWorld* world_;
  std::unique_ptr<Simulator> simulator_;
  int node_ = 0;
  bool building_map_ = false;
  std::size_t next_odometry_ = 0;
  std::size_t next_observation_ = 0;
};

}  // namespace camnet
