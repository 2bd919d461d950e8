#pragma once
// Geometry helpers written once for double and ceres::Jet, shared by the residual functors.
// Only Eigen here: the Jet type (and its cos/sin/atan2/floor overloads, found by ADL) comes in
// with the translation unit that instantiates a functor for automatic differentiation.
//
// Parameter block layouts (see parameter_blocks.h):
//   SE(2) robot pose   [x, y, theta]                  (3)
//   SE(3) pose T_w_b   [tx, ty, tz, qx, qy, qz, qw]   (7, Eigen's quaternion coefficient order)

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace camnet::factor_math {

// The angle equal to `angle` modulo 2π in [-π, π): the wrap used inside residuals, where
// the seam's side does not matter (the squared residual is the same).
template <typename T>
T WrapAngle(const T& angle) {
  using std::floor;
  const T two_pi(2.0 * std::numbers::pi);
  return angle - two_pi * floor((angle + T(std::numbers::pi)) / two_pi);
}

// The rotation vector (axis * angle, angle in [0, π]) of a unit quaternion: Log of its
// rotation. Near the identity it uses the first-order form 2 v / w, whose derivative is exact
// at v = 0 where the general form's sqrt would differentiate to 0/0.
template <typename T>
Eigen::Matrix<T, 3, 1> RotationVectorFromQuaternion(const Eigen::Quaternion<T>& q) {
  using std::atan2;
  using std::sqrt;
  const Eigen::Matrix<T, 3, 1> v = q.vec();
  const T sin_sq = v.squaredNorm();
  if (sin_sq > T(0)) {
    const T sin_half = sqrt(sin_sq);
    // q and -q are the same rotation; taking the hemisphere w >= 0 keeps the angle in [0, π].
    const T half_angle = q.w() < T(0) ? atan2(-sin_half, -q.w()) : atan2(sin_half, q.w());
    return v * (T(2) * half_angle / sin_half);
  }
  return v * (T(2) / q.w());
}

// Views of a 7-vector SE(3) block.
template <typename T>
Eigen::Map<const Eigen::Matrix<T, 3, 1>> Translation(const T* pose3_block) {
  return Eigen::Map<const Eigen::Matrix<T, 3, 1>>(pose3_block);
}
template <typename T>
Eigen::Map<const Eigen::Quaternion<T>> Rotation(const T* pose3_block) {
  return Eigen::Map<const Eigen::Quaternion<T>>(pose3_block + 3);
}

// The rotation Rz(theta) of a robot pose lifted to SE(3), as a quaternion.
template <typename T>
Eigen::Quaternion<T> YawQuaternion(const T& theta) {
  using std::cos;
  using std::sin;
  const T half = T(0.5) * theta;
  return Eigen::Quaternion<T>(cos(half), T(0), T(0), sin(half));
}

// The translation (x, y, 0) of a robot pose lifted to SE(3).
template <typename T>
Eigen::Matrix<T, 3, 1> LiftedTranslation(const T* pose2_block) {
  return Eigen::Matrix<T, 3, 1>(pose2_block[0], pose2_block[1], T(0));
}

}  // namespace camnet::factor_math
