#pragma once
// The true state, for the "ideal" EKF (EkfOptions::truth_jacobians): every Jacobian of the
// filter evaluated at the truth instead of at an estimate, as Huang, Mourikis & Roumeliotis
// use to tell linearization error from everything else. Diagnosis in simulation only: a real
// run has no truth. docs/accuracy.md says what it showed.

#include <cstdint>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

// T_world_cam as (x, y, z, roll, pitch, yaw) in the chart `estimate` is in: of the two
// roll-pitch-yaw triples of one rotation, the one nearer the estimate.
Vec6 TrueXyzRpyNear(const Pose3& T_world_cam, const Vec6& estimate);

class EkfTruth {
 public:
  virtual ~EkfTruth() = default;
  // The true robot pose at t_ns (the latest recorded pose at or before it). Throws
  // std::out_of_range for a time before the run.
  virtual Pose2 RobotAt(std::int64_t t_ns) const = 0;
  // The true T_world_cam of camera cam. Throws std::out_of_range for an unknown camera.
  virtual Pose3 CameraPose(int cam) const = 0;
};

}  // namespace camnet
