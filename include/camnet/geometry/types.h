#pragma once
// Fixed-size Eigen types used across camnet. SE(3) poses are Eigen::Isometry3d
// named after their frames (T_world_cam maps cam coordinates into world).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camnet {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Pose3 = Eigen::Isometry3d;

}  // namespace camnet
