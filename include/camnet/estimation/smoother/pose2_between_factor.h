#pragma once
// SE(2) relative-pose factor between two robot poses: the odometry constraint (and g2o's
// EDGE_SE2).
//
// Blocks: pose_i = [x_i, y_i, θ_i], pose_j = [x_j, y_j, θ_j] (T_world_robot at two times).
// Measurement: z = (t̃, θ̃) = the pose of j seen from i, Between(T_w_i, T_w_j).
// Prediction:
//   t_ij = R(θ_i)ᵀ (t_j − t_i),   θ_ij = θ_j − θ_i
// Error, with the translation in frame i (as Ceres' pose_graph_2d):
//   e = ( t_ij − t̃ ,  Wrap(θ_ij − θ̃) )
// Residual r = U e with UᵀU = Λ, the information of e (sqrt_information.h).
//
// For odometry, Λ = Σ⁻¹ of the increment covariance in (dx, dy, dθ) (OdometryModel): an
// error n in the measured increment's parameters changes e by exactly −n.
// g2o's EDGE_SE2 error is R(θ̃)ᵀ(t_ij − t̃) in its translation part (the same rotated by the
// measured angle), so a g2o information Λ_g2o reads as Λ = J Λ_g2o Jᵀ, J = blockdiag(R(θ̃), 1),
// which gives the identical χ² (see G2oEdgeSe2Information).

#include <Eigen/Core>
#include <cmath>

#include "camnet/estimation/smoother/factor_math.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace ceres {
class CostFunction;
}

namespace camnet {

class Pose2BetweenFactor {
 public:
  static constexpr int kResidualSize = 3;

  // T_i_j: the measured pose of j in i. sqrt_information: U of the error e above.
  Pose2BetweenFactor(const Pose2& T_i_j, const Mat3& sqrt_information)
      : T_i_j_(T_i_j), sqrt_information_(sqrt_information) {}

  // The raw (unwhitened) error e.
  template <typename T>
  void Error(const T* pose_i, const T* pose_j, T* error) const {
    using std::cos;
    using std::sin;
    const T c = cos(pose_i[2]);
    const T s = sin(pose_i[2]);
    const T dx = pose_j[0] - pose_i[0];
    const T dy = pose_j[1] - pose_i[1];
    error[0] = c * dx + s * dy - T(T_i_j_.x);
    error[1] = -s * dx + c * dy - T(T_i_j_.y);
    error[2] = factor_math::WrapAngle(pose_j[2] - pose_i[2] - T(T_i_j_.theta));
  }

  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    T error[kResidualSize];
    Error(pose_i, pose_j, error);
    Whiten<kResidualSize>(sqrt_information_, error, residual);
    return true;
  }

  // An autodiff cost function with blocks (pose_i: 3, pose_j: 3); the caller owns it.
  static ceres::CostFunction* Create(const Pose2& T_i_j, const Mat3& sqrt_information);

 private:
  const Pose2 T_i_j_;
  const Mat3 sqrt_information_;
};

}  // namespace camnet
