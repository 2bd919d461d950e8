#pragma once
// What a planner reads of the estimator at one decision (docs/exploration.md, "The adaptive
// strategy"): the means of the robot and of a set of cameras and their joint covariance, in the
// seam's tangents (camnet/estimation/estimator.h): rows 0-2 the robot (x, y, theta), rows
// 3 + 6i .. 8 + 6i camera cams[i] in the box-plus tangent. The same for either back-end; every
// prediction of the planner (camnet/explore/plan_prediction.h) works on a copy of it.

#include <vector>

#include <Eigen/Core>

#include "camnet/estimation/estimator.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

struct BeliefSnapshot {
  Pose2 robot;
  std::vector<int> cams;
  std::vector<Pose3> T_world_cam;  // cams[i]'s
  Eigen::MatrixXd covariance;      // (3 + 6n) x (3 + 6n)

  // The snapshot of `belief` over `cams` (each mapped; all of them when empty).
  static BeliefSnapshot Of(const Estimator& belief, std::vector<int> cams = {});

  int NumCameras() const { return static_cast<int>(cams.size()); }
  int Dimension() const { return 3 + 6 * NumCameras(); }
  // Index i with cams[i] == cam, or -1.
  int IndexOf(int cam) const;
  // First row of camera i's block.
  static int Row(int i) { return 3 + 6 * i; }
};

}  // namespace camnet
