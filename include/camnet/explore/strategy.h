#pragma once
// Where the robot goes next (docs/exploration.md). A strategy sees what the robot knows (the
// exploration graph, where it is, which cameras the map holds and where each was first seen)
// and the estimator's belief through the Estimator seam, never which back-end that is, and
// never the simulator's truth.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/estimation/estimator.h"
#include "camnet/explore/exploration_graph.h"

namespace camnet {

// A mapped camera's calibration as the robot knows it: what its images are measured with.
struct KnownIntrinsics {
  CameraModel camera;
  Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics> covariance =
      Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>::Zero();
};

struct ExplorationState {
  ExplorationGraph graph;
  int node = 0;         // where the robot is
  int origin_node = 0;  // where the first camera was mapped (the robot starts in its view)
  std::map<int, int> camera_node;  // mapped camera -> the node it was first seen from
  // The camera mapped at the latest arrival (the moment the paper's strategies return).
  std::optional<int> new_camera;
  int decisions = 0;
  double distance_m = 0.0;  // the robot's odometer
  // How many cameras the network has (ExplorationRobot::NetworkSize; 0 when unknown).
  int network_size = 0;
  // Where each visited place is, by the robot's estimate at its latest arrival there: the
  // robot pose in the world, and, for a place with a mapped camera, the robot seen from that
  // camera (T_cam_robot), so the place moves with the camera's estimate.
  std::map<int, Pose2> node_pose;
  std::map<int, Pose3> node_in_camera;
  std::map<int, KnownIntrinsics> intrinsics;  // mapped camera -> its calibration
};

// What the planner expected of a plan, to be held against what driving it gave
// (DecisionRecord): traces (m^2) of the position blocks of the cameras mapped when it was
// chosen (before and after the plan), of the camera it expects to find (NaN when none), and
// of the robot's x-y at the plan's end.
struct PlanForecast {
  std::vector<int> cams;
  double map_position_trace_before = 0.0;
  double map_position_trace = 0.0;
  double new_camera_position_trace = 0.0;
  double robot_position_trace = 0.0;
};

// A decision: drive `route` (known edges, then at most one unexplored edge at its end).
struct Plan {
  Route route;
  std::string reason;  // a few words for the log ("explore edge 12", "return to camera 3")
  std::optional<PlanForecast> forecast;  // from a strategy that predicts
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  // True when Next reads the belief's covariances (the loop then refreshes the smoother's
  // marginals before each decision).
  virtual bool NeedsBelief() const { return false; }
  // The next plan, or nullopt when the exploration is over.
  virtual std::optional<Plan> Next(const ExplorationState& state, const Estimator& belief) = 0;
  // False for a strategy that goes on once every camera is found (it ends by returning no
  // plan).
  virtual bool StopsWhenAllFound() const { return true; }
  // Why the strategy ended, when it says (e.g. a bound reached or out of reach).
  virtual std::string Verdict() const { return ""; }
};

// The paper's three strategies by name: "depth", "nearest", "origin" (std::invalid_argument
// listing the names otherwise).
std::unique_ptr<Strategy> MakeHeuristicStrategy(const std::string& name);
const std::vector<std::string>& HeuristicStrategyNames();

// The frontier nearest to `anchor` (by distance over explored edges; the anchor itself first),
// the route there from where the robot is, and the frontier's shortest unexplored edge
// appended: where exploration goes on. The paper's strategies explore in the same order
// (anchor = the node of the latest discovery) and differ only in their returns. nullopt when
// no frontier is reachable.
std::optional<Plan> PlanToNearestFrontier(const ExplorationState& state, int anchor);

}  // namespace camnet
