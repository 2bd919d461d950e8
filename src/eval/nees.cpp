// Pose errors and NEES (camnet/eval/nees.h).

#include "camnet/eval/nees.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "camnet/geometry/floor_chart.h"
#include "camnet/geometry/pose3.h"

namespace camnet {

Vec6 CameraPoseError(const Pose3& T_world_cam_est, const Pose3& T_world_cam_true) {
  return BoxMinus(T_world_cam_est, T_world_cam_true);
}

Vec6 CameraPoseFloorError(const Pose3& T_world_cam_est, const Pose3& T_world_cam_true) {
  return FloorChartMinus(T_world_cam_true, T_world_cam_est);
}

Mat6 CameraCovarianceInFloorChart(const Pose3& T_world_cam_est, const Mat6& covariance) {
  const Mat6 A = FloorChartFromBoxPlus(T_world_cam_est);
  return A * covariance * A.transpose();
}

Vec3 RobotPoseError(const Pose2& est, const Pose2& truth) {
  return Vec3(est.x - truth.x, est.y - truth.y, WrapAngle(est.theta - truth.theta));
}

double Nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance) {
  if (covariance.rows() != error.size() || covariance.cols() != error.size()) {
    throw std::invalid_argument("Nees: a " + std::to_string(error.size()) +
                                "-vector needs a square covariance of that size");
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success || !error.allFinite()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return llt.matrixL().solve(error).squaredNorm();
}

double EllipseArea3Sigma(const Eigen::MatrixXd& covariance) {
  if (covariance.rows() < 2 || covariance.cols() < 2) {
    throw std::invalid_argument("EllipseArea3Sigma: covariance smaller than 2x2");
  }
  const double det = covariance.topLeftCorner<2, 2>().determinant();
  return 9.0 * std::numbers::pi * std::sqrt(std::max(det, 0.0));
}

}  // namespace camnet
