#pragma once
// Prior on an SE(3) pose (a camera's T_world_cam, or any pose-graph vertex): fixes the gauge,
// or carries a surveyed camera pose into the problem.
//
// Block: pose = [t, q] of T (7). Constant: the prior mean T̄ and its covariance Σ in camnet's
// ⊞ tangent (x, y, z, rx, ry, rz) — the same tangent as the block's manifold, so that at
// T = T̄ ⊞ ξ the error is exactly ξ:
//   e = T ⊟ T̄ = ( t − t̄ ,  Log(R R̄ᵀ) ).
// Residual r = U e with UᵀU = Σ⁻¹.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camnet/estimation/smoother/factor_math.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/types.h"

namespace ceres {
class CostFunction;
}

namespace camnet {

class Pose3PriorFactor {
 public:
  static constexpr int kResidualSize = 6;

  Pose3PriorFactor(const Pose3& mean, const Mat6& sqrt_information)
      : t_mean_(mean.translation()),
        q_mean_(Eigen::Quaterniond(mean.linear()).normalized()),
        sqrt_information_(sqrt_information) {}

  // The raw (unwhitened) error e.
  template <typename T>
  void Error(const T* pose, T* error) const {
    Eigen::Map<Eigen::Matrix<T, 3, 1>> error_translation(error);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> error_rotation(error + 3);
    error_translation = factor_math::Translation(pose) - t_mean_.cast<T>();
    error_rotation = factor_math::RotationVectorFromQuaternion<T>(factor_math::Rotation(pose) *
                                                                  q_mean_.cast<T>().conjugate());
  }

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    T error[kResidualSize];
    Error(pose, error);
    Whiten<kResidualSize>(sqrt_information_, error, residual);
    return true;
  }

  // An autodiff cost function with one block (pose: 7); the caller owns it.
  static ceres::CostFunction* Create(const Pose3& mean, const Mat6& sqrt_information);

 private:
  const Vec3 t_mean_;
  const Eigen::Quaterniond q_mean_;
  const Mat6 sqrt_information_;
};

}  // namespace camnet
