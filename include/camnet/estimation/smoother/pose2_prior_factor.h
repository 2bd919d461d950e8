#pragma once
// Prior on an SE(2) robot pose: fixes the gauge of a robot-only problem (or anchors the first
// pose of a run at its known start).
//
// Block: pose = [x, y, θ]. Constant: the prior mean p̄ = (x̄, ȳ, θ̄) and its covariance Σ over
// (x, y, θ), the same parameters as the EKF's robot state.
// Error: e = ( x − x̄ , y − ȳ , Wrap(θ − θ̄) ). Residual r = U e with UᵀU = Σ⁻¹.

#include <Eigen/Core>

#include "camnet/estimation/smoother/factor_math.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace ceres {
class CostFunction;
}

namespace camnet {

class Pose2PriorFactor {
 public:
  static constexpr int kResidualSize = 3;

  Pose2PriorFactor(const Pose2& mean, const Mat3& sqrt_information)
      : mean_(mean), sqrt_information_(sqrt_information) {}

  // The raw (unwhitened) error e.
  template <typename T>
  void Error(const T* pose, T* error) const {
    error[0] = pose[0] - T(mean_.x);
    error[1] = pose[1] - T(mean_.y);
    error[2] = factor_math::WrapAngle(pose[2] - T(mean_.theta));
  }

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    T error[kResidualSize];
    Error(pose, error);
    Whiten<kResidualSize>(sqrt_information_, error, residual);
    return true;
  }

  // An autodiff cost function with one block (pose: 3); the caller owns it.
  static ceres::CostFunction* Create(const Pose2& mean, const Mat3& sqrt_information);

 private:
  const Pose2 mean_;
  const Mat3 sqrt_information_;
};

}  // namespace camnet
