#pragma once
// What the explorer may ask of the robot, and all it hears back (docs/exploration.md). On a real
// robot this is its driver and its camera network; in simulation it is
// camnet/experiment/sim_exploration_robot.h. While doing what it is asked the robot produces
// events (its odometry, its cameras' detections), which it hands to the mapping session in
// time order: that is the only way anything about the cameras reaches the explorer.

#include <string>
#include <vector>

#include "camnet/explore/exploration_graph.h"
#include "camnet/pipeline/mapping_session.h"

namespace camnet {

class ExplorationRobot {
 public:
  virtual ~ExplorationRobot() = default;

  // The node the robot is at (a place it recognizes: a junction, a door, a node of the graph).
  virtual int Node() const = 0;
  // The edges leaving it, with their lengths.
  virtual std::vector<EdgeAtNode> EdgesHere() const = 0;
  // Drives `edge` (one of EdgesHere()) to its other end, feeding `session`; returns the node
  // reached. Throws std::invalid_argument for an edge that does not leave this node.
  virtual int Drive(int edge, MappingSession& session) = 0;
  // Performs the calibration manoeuvre (the configured local path) in front of a camera that
  // watches this place and has not been calibrated, feeding `session`. False when no such
  // camera watches here (nothing is done); *why says why when it could not be done.
  virtual bool CalibrateHere(MappingSession& session, std::string* why) = 0;
  // Metres driven so far, manoeuvres included (the robot's own odometer).
  virtual double DistanceDriven() const = 0;
  // How many cameras the network has (its cameras are connected: their number is known, where
  // they hang is not), or 0 when unknown. The exploration ends once that many are found.
  virtual int NetworkSize() const = 0;
};

}  // namespace camnet
