#pragma once
// Errors of pose estimates against ground truth and their normalized estimation error squared
// (NEES) e^T P^-1 e. With a consistent estimator the NEES of a d-dof estimate is chi-square
// with d degrees of freedom: mean d.
//
// Camera poses: e = BoxMinus(T_est, T_true) = (t_est - t_true, Log(R_est R_true^T)), the same
// box-plus tangent as the 6x6 covariance the back-ends report (camnet/geometry/pose3.h). Robot
// poses: e = (x_est - x_true, y_est - y_true, wrap(theta_est - theta_true)) against the 3x3
// covariance in (x, y, theta).

#include <Eigen/Core>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

Vec6 CameraPoseError(const Pose3& T_world_cam_est, const Pose3& T_world_cam_true);

// The same error read in the floor chart (camnet/geometry/floor_chart.h), where a turn about a
// vertical axis (the robot's heading error carried into the map) is linear at any angle:
// zeta = FloorChartMinus(T_true, T_est), the truth seen from the estimate, to be tested against
// the estimate's covariance in that chart, CameraCovarianceInFloorChart.
Vec6 CameraPoseFloorError(const Pose3& T_world_cam_est, const Pose3& T_world_cam_true);
// A P A^T with A = FloorChartFromBoxPlus(T_world_cam_est): a box-plus covariance at the estimate
// in the floor chart at the estimate (the same Gaussian to first order).
Mat6 CameraCovarianceInFloorChart(const Pose3& T_world_cam_est, const Mat6& covariance);
Vec3 RobotPoseError(const Pose2& est, const Pose2& truth);

// e^T P^-1 e through a Cholesky factorization of P. NaN when P is not positive definite (a
// covariance that claims zero uncertainty in some direction has no finite NEES).
double Nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance);

// The 3-sigma area of the x-y marginal of a pose covariance: the ellipse x^T P_xy^-1 x <= 9
// has area 9 pi sqrt(det P_xy) (m^2). Reads the top-left 2x2 block of any covariance whose
// first two coordinates are x and y (the robot's 3x3 and the cameras' 6x6 alike).
double EllipseArea3Sigma(const Eigen::MatrixXd& covariance);

}  // namespace camnet
