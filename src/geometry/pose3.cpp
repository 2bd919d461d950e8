#include "camnet/geometry/pose3.h"

#include "camnet/geometry/rpy.h"
#include "camnet/geometry/so3.h"

namespace camnet {

Pose3 BoxPlus(const Pose3& T, const Vec6& xi) {
  Pose3 out = Pose3::Identity();
  out.linear() = ExpSO3(xi.tail<3>()) * T.linear();
  out.translation() = T.translation() + xi.head<3>();
  return out;
}

Vec6 BoxMinus(const Pose3& T1, const Pose3& T0) {
  Vec6 xi;
  xi.head<3>() = T1.translation() - T0.translation();
  xi.tail<3>() = LogSO3(T1.linear() * T0.linear().transpose());
  return xi;
}

Pose3 Compose(const Pose3& T_a_b, const Pose3& T_b_c) { return T_a_b * T_b_c; }

Pose3 Inverse(const Pose3& T_a_b) { return T_a_b.inverse(Eigen::Isometry); }

Pose3 Between(const Pose3& T_w_a, const Pose3& T_w_b) {
  return T_w_a.inverse(Eigen::Isometry) * T_w_b;
}

Mat6 ComposeJacobianLeft(const Pose3& T_a_b, const Pose3& T_b_c) {
  // t_ac = R_ab t_bc + t_ab: perturbing R_ab on the left by dphi moves t_ac by
  // dphi x (R_ab t_bc); R_ac picks up the same left rotation.
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(0, 3) = -Hat(T_a_b.linear() * T_b_c.translation());
  return J;
}

Mat6 ComposeJacobianRight(const Pose3& T_a_b, const Pose3& /*T_b_c*/) {
  // R_ab Exp(dphi) R_bc = Exp(R_ab dphi) R_ab R_bc; dt_bc is rotated by R_ab.
  Mat6 J = Mat6::Zero();
  J.block<3, 3>(0, 0) = T_a_b.linear();
  J.block<3, 3>(3, 3) = T_a_b.linear();
  return J;
}

Mat6 InverseJacobian(const Pose3& T) {
  // (Exp(dphi) R)^T = Exp(-R^T dphi) R^T, and t_inv = -R^T t picks up
  // -R^T dt - R^T [t]x dphi.
  const Mat3 Rt = T.linear().transpose();
  Mat6 J = Mat6::Zero();
  J.block<3, 3>(0, 0) = -Rt;
  J.block<3, 3>(0, 3) = -Rt * Hat(T.translation());
  J.block<3, 3>(3, 3) = -Rt;
  return J;
}

Mat6 BetweenJacobianFirst(const Pose3& T_w_a, const Pose3& T_w_b) {
  const Pose3 T_a_w = Inverse(T_w_a);
  return ComposeJacobianLeft(T_a_w, T_w_b) * InverseJacobian(T_w_a);
}

Mat6 BetweenJacobianSecond(const Pose3& T_w_a, const Pose3& T_w_b) {
  return ComposeJacobianRight(Inverse(T_w_a), T_w_b);
}

Vec6 ToXyzRpy(const Pose3& T) {
  Vec6 v;
  v.head<3>() = T.translation();
  v.tail<3>() = RpyFromRotation(T.linear());
  return v;
}

Pose3 FromXyzRpy(const Vec6& xyz_rpy) {
  Pose3 T = Pose3::Identity();
  T.linear() = RotationFromRpy(xyz_rpy.tail<3>());
  T.translation() = xyz_rpy.head<3>();
  return T;
}

Mat6 XyzRpyToTangent(const Vec6& xyz_rpy) {
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(3, 3) = RpyRateToLeftTangent(xyz_rpy.tail<3>());
  return J;
}

Mat6 TangentToXyzRpy(const Vec6& xyz_rpy) {
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(3, 3) = LeftTangentToRpyRate(xyz_rpy.tail<3>());
  return J;
}

Vec6 TangentFromCeresTangent(const Vec6& xi_ceres) {
  Vec6 xi = xi_ceres;
  xi.tail<3>() *= kCeresQuaternionTangentScale;
  return xi;
}

Mat6 CovarianceFromCeresTangent(const Mat6& cov_ceres_tangent) {
  Vec6 scale;
  scale << 1.0, 1.0, 1.0, kCeresQuaternionTangentScale, kCeresQuaternionTangentScale,
      kCeresQuaternionTangentScale;
  return scale.asDiagonal() * cov_ceres_tangent * scale.asDiagonal();
}

}  // namespace camnet
