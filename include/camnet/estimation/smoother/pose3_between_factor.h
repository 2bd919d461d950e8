#pragma once
// SE(3) relative-pose factor between two poses (g2o's EDGE_SE3:QUAT).
//
// Blocks: pose_i, pose_j = [t, q] of T_w_i, T_w_j (parameter_blocks.h).
// Measurement: z = T̃_ij = (t̃, q̃), the pose of j seen from i.
// Prediction: T_ij = T_w_i⁻¹ T_w_j, i.e. q_ij = q_i⁻¹ q_j, t_ij = q_i⁻¹ (t_j − t_i).
// Error: the discrepancy T_err = T̃_ij⁻¹ T_ij, expressed in the measured frame j̃ as g2o does:
//   t_err = q̃⁻¹ (t_ij − t̃),   q_err = q̃⁻¹ q_ij
//   e = ( t_err , Log(q_err) )     Log = rotation vector, angle in [0, π]
// Residual r = U e with UᵀU = Λ, the information of e (sqrt_information.h).
//
// Relation to g2o: g2o's error is (t_err, vec(q_err)) with w ≥ 0, and vec(q_err) =
// sin(θ/2)·axis = Log(q_err)/2 + O(θ³). So g2o's χ² with information Λ_g2o is, to first
// order, this factor's χ² with Λ = D Λ_g2o D, D = diag(1, 1, 1, ½, ½, ½). Log is used rather
// than 2·vec(q) because it stays monotone in the angle up to π (2·vec(q) flattens out past
// 90°, which weakens large loop-closure errors) and because it is the Log of camnet's ⊟.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camnet/estimation/smoother/factor_math.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/types.h"

namespace ceres {
class CostFunction;
}

namespace camnet {

class Pose3BetweenFactor {
 public:
  static constexpr int kResidualSize = 6;

  // T_i_j: the measured pose of j in i. sqrt_information: U of the error e above.
  Pose3BetweenFactor(const Pose3& T_i_j, const Mat6& sqrt_information)
      : t_i_j_(T_i_j.translation()),
        q_i_j_(Eigen::Quaterniond(T_i_j.linear()).normalized()),
        sqrt_information_(sqrt_information) {}

  // The raw (unwhitened) error e.
  template <typename T>
  void Error(const T* pose_i, const T* pose_j, T* error) const {
    const Eigen::Quaternion<T> q_i_inv = factor_math::Rotation(pose_i).conjugate();
    const Eigen::Quaternion<T> q_ij = q_i_inv * factor_math::Rotation(pose_j);
    const Eigen::Matrix<T, 3, 1> t_ij =
        q_i_inv * (factor_math::Translation(pose_j) - factor_math::Translation(pose_i));
    const Eigen::Quaternion<T> q_meas_inv = q_i_j_.cast<T>().conjugate();
    Eigen::Map<Eigen::Matrix<T, 3, 1>> error_translation(error);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> error_rotation(error + 3);
    error_translation = q_meas_inv * (t_ij - t_i_j_.cast<T>());
    error_rotation = factor_math::RotationVectorFromQuaternion<T>(q_meas_inv * q_ij);
  }

  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    T error[kResidualSize];
    Error(pose_i, pose_j, error);
    Whiten<kResidualSize>(sqrt_information_, error, residual);
    return true;
  }

  // An autodiff cost function with blocks (pose_i: 7, pose_j: 7); the caller owns it.
  static ceres::CostFunction* Create(const Pose3& T_i_j, const Mat6& sqrt_information);

 private:
  const Vec3 t_i_j_;
  const Eigen::Quaterniond q_i_j_;
  const Mat6 sqrt_information_;
};

}  // namespace camnet
