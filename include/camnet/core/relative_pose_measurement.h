#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camnet {

// The metric measurement of the robot in one camera from one image: z = T_cam_robot, with its
// covariance in the project's ⊞ convention (δt, δφ), T ⊞ ξ = (t + δt, Exp(δφ)·R).
struct RelativePoseMeasurement {
  int cam = 0;
  std::int64_t t_ns = 0;
  Eigen::Isometry3d T_cam_robot = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  double rms_px = 0.0;
  int num_points = 0;
};

}  // namespace camnet
