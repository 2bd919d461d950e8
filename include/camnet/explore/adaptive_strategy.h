#pragma once
// The adaptive strategy (docs/exploration.md, "The adaptive strategy"): at each decision it
// forecasts candidate plans on a snapshot of the belief (camnet/explore/plan_prediction.h) and
// drives the one whose forecast map is best for its distance. A candidate explores the
// frontier edge of one of the nearest frontiers, optionally by way of mapped cameras first
// (arriving at each along one of its known edges: "from a new direction"). Its cost is
//   U(map after the plan) + lambda * (the plan's length),
// U a criterion on the cameras' position covariance (the camera the plan expects to find
// included: the joint log det, its trace, the sum of the 3-sigma ellipse areas, or the sum of
// each camera's own log det), and lambda annealed with the known part f of the network (found
// cameras / network size): lambda = lambda_start (1 - f) + lambda_end f, optionally in units
// relative to the world (lambda_relative).
//
// The bound mode maps every camera to a 3-sigma bound in the map's own frame (relative to the
// first camera): it explores like the adaptive strategy, and once every camera is found keeps
// revisiting, each time the revisit whose forecast removes the most excess over the bound per
// metre, until the bound holds or no revisit is forecast to help (Verdict says which).

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "camnet/explore/plan_prediction.h"
#include "camnet/explore/strategy.h"
#include "camnet/target/target_model.h"

namespace camnet {

enum class InformationCriterion { kLogDet, kTrace, kArea, kMarginalLogDet };

// "d", "a", "area" or "m".
std::string InformationCriterionName(InformationCriterion c);

struct AdaptiveOptions {
  InformationCriterion criterion = InformationCriterion::kLogDet;
  // Weight of distance (criterion units per metre: nats/m for d and m, m^2/m for a and area) at the
  // start and once the whole network is known; >= 0. The default is the sweep's knee on
  // 30-node Delaunay graphs with the default odometry (docs/exploration.md).
  double lambda_start = 0.6;
  double lambda_end = 0.6;
  // When set, lambda is relative: multiplied by sqrt(n) / s, n the network's size and s the
  // places' spacing (ExplorationGraph::Spacing): lambda is then per world diameter, the
  // diameter of n places of uniform density being about sqrt(n) s.
  bool lambda_relative = false;
  // Goals per plan: 1 explores the best frontier directly; h > 1 also considers up to h - 1
  // mapped cameras on the way.
  int horizon = 2;
  int frontiers = 3;       // >= 1: the nearest frontiers considered
  int detour_cameras = 4;  // >= 1: the nearest mapped cameras considered as each stop
  // >= 1: the directions a mapped camera may be reached from (its known edges), the shortest
  // routes first.
  int arrivals = 6;
  // When the robot's 1-sigma position (largest axis, m) exceeds this, only plans that visit a
  // mapped camera first are considered (+inf: never forced).
  double robot_sigma_cap_m = 1.0e9;
  // Bound mode when > 0: every camera's 3-sigma x-y position (largest axis, m, own frame).
  double bound_sigma3_m = 0.0;
  // The turn assumed at the start of an edge whose far end is unknown (rad).
  double unknown_turn_rad = 1.5707963267948966;
  PredictionOptions prediction;
  double pixel_sigma_px = 0.3;  // the cameras' corner noise
  void Validate() const;        // std::invalid_argument naming the field
};

// `target` is the target the robot carries (its corners give the visits' noise).
std::unique_ptr<Strategy> MakeAdaptiveStrategy(std::shared_ptr<const TargetModel> target,
                                               const AdaptiveOptions& options);

// Any strategy by its spec: the paper's "depth", "nearest", "origin"; "adaptive"; "bound"
// (the bound mode, options.bound_sigma3_m or 0.10 m when that is 0); and "adaptive@L" /
// "bound@L", the same with lambda_start = lambda_end = L (a lambda sweep's points).
// std::invalid_argument naming the spec otherwise.
std::unique_ptr<Strategy> MakeStrategy(const std::string& spec,
                                       std::shared_ptr<const TargetModel> target,
                                       AdaptiveOptions options);
// Throws as MakeStrategy would, without building one.
void CheckStrategySpec(const std::string& spec);

// "d" / "a" / "area" / "m" (std::invalid_argument otherwise).
InformationCriterion ParseInformationCriterion(const std::string& name);

// The position block (x, y, z) of every camera of `belief`, in the world frame (origin < 0) or
// relative to camera `origin` (its own block is then left out), as one 3m x 3m covariance.
Eigen::MatrixXd CameraPositionCovariance(const BeliefSnapshot& belief, int origin = -1);

}  // namespace camnet
