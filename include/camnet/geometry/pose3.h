#pragma once
// SE(3) poses (Eigen::Isometry3d) and THE perturbation convention of camnet.
//
// Tangent vector xi = (dt, dphi) in R^6, translation first:
//   T [+] xi = ( t + dt , Exp(dphi) * R )
// i.e. additive translation and a LEFT (world-frame) rotation perturbation,
// with dphi a rotation vector in radians. Every 6x6 pose covariance is over
// this tangent, ordered (x, y, z, rx, ry, rz). All Jacobians below are with
// respect to this tangent on both input and output. See docs/conventions.md.
//
// Ceres: ProductManifold<EuclideanManifold<3>, EigenQuaternionManifold> on
// (t, q) is the same LEFT perturbation, but its quaternion tangent is HALF the
// rotation vector (Plus is [cos|d|, sin|d| d/|d|] * q, i.e. Exp(2 d) * R).
// So xi = diag(1,1,1,2,2,2) * xi_ceres; convert Ceres tangent-space covariances
// with CovarianceFromCeresTangent (tested in tests/geometry/pose3_test.cpp).

#include "camnet/geometry/types.h"

namespace camnet {

// T [+] xi.
Pose3 BoxPlus(const Pose3& T, const Vec6& xi);
// xi with T0 [+] xi = T1: (t1 - t0, LogSO3(R1 * R0^T)).
Vec6 BoxMinus(const Pose3& T1, const Pose3& T0);

// T_a_c = T_a_b * T_b_c.
Pose3 Compose(const Pose3& T_a_b, const Pose3& T_b_c);
// T_b_a from T_a_b (exact for a rigid transform).
Pose3 Inverse(const Pose3& T_a_b);
// T_a_b = T_w_a^-1 * T_w_b.
Pose3 Between(const Pose3& T_w_a, const Pose3& T_w_b);

// d(T_a_b * T_b_c) / d xi_ab = [[I, -[R_ab t_bc]x], [0, I]].
Mat6 ComposeJacobianLeft(const Pose3& T_a_b, const Pose3& T_b_c);
// d(T_a_b * T_b_c) / d xi_bc = blockdiag(R_ab, R_ab).
Mat6 ComposeJacobianRight(const Pose3& T_a_b, const Pose3& T_b_c);
// d(T^-1) / d xi = [[-R^T, -R^T [t]x], [0, -R^T]].
Mat6 InverseJacobian(const Pose3& T);
// d Between(T_w_a, T_w_b) / d xi_wa and / d xi_wb.
Mat6 BetweenJacobianFirst(const Pose3& T_w_a, const Pose3& T_w_b);
Mat6 BetweenJacobianSecond(const Pose3& T_w_a, const Pose3& T_w_b);

// The EKF's camera parameters (x, y, z, roll, pitch, yaw); rpy as in rpy.h.
Vec6 ToXyzRpy(const Pose3& T);
Pose3 FromXyzRpy(const Vec6& xyz_rpy);
// d xi / d(xyz, rpy) = blockdiag(I, RpyRateToLeftTangent(rpy)).
Mat6 XyzRpyToTangent(const Vec6& xyz_rpy);
// Its inverse, blockdiag(I, LeftTangentToRpyRate(rpy)); throws
// std::domain_error at pitch +-90 deg.
Mat6 TangentToXyzRpy(const Vec6& xyz_rpy);

// The rotation vector per unit of Ceres' EigenQuaternionManifold tangent.
inline constexpr double kCeresQuaternionTangentScale = 2.0;
// xi from a Ceres ProductManifold<EuclideanManifold<3>, EigenQuaternionManifold>
// tangent (translation unchanged, rotation doubled).
Vec6 TangentFromCeresTangent(const Vec6& xi_ceres);
// S * cov * S with S = diag(1, 1, 1, 2, 2, 2): a covariance that Ceres reports in
// that manifold's tangent space (e.g. Covariance::GetCovarianceBlockInTangentSpace),
// expressed in camnet's (dt, dphi).
Mat6 CovarianceFromCeresTangent(const Mat6& cov_ceres_tangent);

}  // namespace camnet
