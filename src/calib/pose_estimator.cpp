#include "camnet/calib/pose_estimator.h"

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "camnet/calib/calibration_data.h"
#include "camnet/geometry/so3.h"
#include "reprojection_residual.h"

namespace camnet {
namespace {

using calib_internal::BlockToPose;
using calib_internal::PoseToBlock;

std::optional<Eigen::Isometry3d> InitialPose(const CameraModel& camera,
                                             const std::vector<Eigen::Vector3d>& points_target,
                                             const std::vector<Eigen::Vector2d>& pixels) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    object.emplace_back(points_target[i].x(), points_target[i].y(), points_target[i].z());
    image.emplace_back(pixels[i].x(), pixels[i].y());
  }
  cv::Mat K, dist;
  cv::eigen2cv(Eigen::Matrix3d(camera.K()), K);
  cv::eigen2cv(Eigen::Matrix<double, 5, 1>(camera.Distortion()), dist);
  cv::Mat rvec, tvec;
  // SQPnP: globally optimal for planar and non-planar layouts alike, no initial guess needed.
  bool ok = false;
  try {
    ok = cv::solvePnP(object, image, K, dist, rvec, tvec, false, cv::SOLVEPNP_SQPNP);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || !cv::checkRange(rvec) || !cv::checkRange(tvec)) return std::nullopt;
  const Eigen::Vector3d r(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = ExpSO3(r);
  T.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return T;
}

}  // namespace

std::optional<TargetPoseEstimate> EstimatePose(const CameraModel& camera,
                                               const std::vector<Eigen::Vector3d>& points_target,
                                               const std::vector<Eigen::Vector2d>& pixels,
                                               const PoseEstimateOptions& options) {
  if (points_target.size() != pixels.size()) {
    throw std::invalid_argument("EstimatePose: " + std::to_string(points_target.size()) +
                                " points but " + std::to_string(pixels.size()) + " pixels");
  }
  camera.Validate();
  options.Validate();
  const int n = static_cast<int>(pixels.size());
  if (n < options.min_points) return std::nullopt;

  const std::optional<Eigen::Isometry3d> start = InitialPose(camera, points_target, pixels);
  if (!start) return std::nullopt;

  // Levenberg-Marquardt on the reprojection error, intrinsics held fixed.
  IntrinsicsVector params = camera.params;
  Eigen::Matrix<double, 7, 1> pose = PoseToBlock(*start);
  ceres::Problem problem;
  problem.AddParameterBlock(params.data(), kNumIntrinsics);
  problem.SetParameterBlockConstant(params.data());
  problem.AddParameterBlock(pose.data(), calib_internal::kPoseBlockSize,
                            new calib_internal::PoseManifold());
  ceres::LossFunction* loss =
      options.huber_scale_px > 0.0 ? new ceres::HuberLoss(options.huber_scale_px) : nullptr;
  for (int i = 0; i < n; ++i) {
    problem.AddResidualBlock(
        calib_internal::TargetPointReprojection::Create(points_target[i], pixels[i]), loss,
        params.data(), pose.data());
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return std::nullopt;

  TargetPoseEstimate estimate;
  estimate.T_cam_target = BlockToPose(pose.data());
  estimate.num_points = n;

  // J = d(residuals)/d(dt, dphi) at the solution: with p_cam = Exp(dphi) R p + t + dt,
  // d p_cam / d(dt, dphi) = [I, -[R p]x]. J_K = d(residuals)/d(intrinsics).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, kNumIntrinsics> cross = Eigen::Matrix<double, 6, kNumIntrinsics>::Zero();
  double sum_sq = 0.0;
  const Eigen::Matrix3d R = estimate.T_cam_target.linear();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d Rp = R * points_target[i];
    const Eigen::Vector3d p_cam = Rp + estimate.T_cam_target.translation();
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> J_point;
    Eigen::Matrix<double, 2, kNumIntrinsics> J_params;
    if (!camera.Project(p_cam, &uv, &J_point, &J_params)) return std::nullopt;
    sum_sq += (uv - pixels[i]).squaredNorm();
    Eigen::Matrix<double, 3, 6> J_pose;
    J_pose << Eigen::Matrix3d::Identity(), -Hat(Rp);
    const Eigen::Matrix<double, 2, 6> J = J_point * J_pose;
    information += J.transpose() * J;
    cross += J.transpose() * J_params;
  }
  estimate.rms_px = std::sqrt(sum_sq / n);
  if (!(estimate.rms_px <= options.max_rms_px)) return std::nullopt;

  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(information);
  const Eigen::Matrix<double, 6, 1> d = ldlt.vectorD();
  if (ldlt.info() != Eigen::Success || d.minCoeff() <= 1e-12 * d.maxCoeff()) return std::nullopt;
  const Eigen::Matrix<double, 6, 6> unit_covariance =
      ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  const double sigma = options.covariance_scaling == CovarianceScaling::kKnownPixelSigma
                           ? options.pixel_sigma_px
                           : (2 * n > 6 ? std::sqrt(sum_sq / (2 * n - 6)) : options.pixel_sigma_px);
  estimate.covariance = unit_covariance * (sigma * sigma);
  if (options.intrinsics_covariance) {
    // The fitted pose moves with the intrinsics as d xi = -(J^T J)^-1 J^T J_K dK.
    const Eigen::Matrix<double, 6, kNumIntrinsics> A = -unit_covariance * cross;
    estimate.covariance += A * (*options.intrinsics_covariance) * A.transpose();
  }
  estimate.covariance = 0.5 * (estimate.covariance + estimate.covariance.transpose()).eval();
  return estimate;
}

namespace {

// The reprojection RMS of each tag (4 consecutive points) at the pose `T_cam_target`.
std::vector<double> TagRms(const CameraModel& camera, const Eigen::Isometry3d& T_cam_target,
                           const std::vector<Eigen::Vector3d>& points,
                           const std::vector<Eigen::Vector2d>& pixels) {
  std::vector<double> rms;
  for (std::size_t first = 0; first + 4 <= points.size(); first += 4) {
    double sum = 0.0;
    for (std::size_t i = first; i < first + 4; ++i) {
      Eigen::Vector2d uv;
      const bool in_front = camera.Project(T_cam_target * points[i], &uv, nullptr, nullptr);
      sum += in_front ? (uv - pixels[i]).squaredNorm() : std::numeric_limits<double>::infinity();
    }
    rms.push_back(std::sqrt(sum / 4));
  }
  return rms;
}

}  // namespace

std::optional<RelativePoseMeasurement> EstimateTargetPose(const CameraModel& camera,
                                                          const TargetModel& target,
                                                          const ImageObservation& observation,
                                                          const PoseEstimateOptions& options) {
  // Four consecutive points per tag (MakeTagCalibrationImage), so a tag can be dropped whole.
  const CalibrationImage image = MakeTagCalibrationImage(target, observation);
  std::vector<Eigen::Vector3d> points_robot;
  std::vector<Eigen::Vector2d> pixels;
  for (const PatchView& patch : image.patches) {
    points_robot.insert(points_robot.end(), patch.points_target.begin(), patch.points_target.end());
    pixels.insert(pixels.end(), patch.pixels.begin(), patch.pixels.end());
  }
  std::optional<TargetPoseEstimate> estimate = EstimatePose(camera, points_robot, pixels, options);
  // A refused fit may be one bad tag (a wrong id, displaced corners): fit without the rms
  // limit, drop the tag that fits worst, and try again.
  PoseEstimateOptions unlimited = options;
  unlimited.max_rms_px = std::numeric_limits<double>::max();
  for (int dropped = 0; !estimate && dropped < options.max_outlier_tags; ++dropped) {
    const std::optional<TargetPoseEstimate> loose =
        EstimatePose(camera, points_robot, pixels, unlimited);
    if (!loose) break;
    const std::vector<double> rms = TagRms(camera, loose->T_cam_target, points_robot, pixels);
    const std::size_t worst =
        static_cast<std::size_t>(std::max_element(rms.begin(), rms.end()) - rms.begin());
    points_robot.erase(points_robot.begin() + 4 * worst, points_robot.begin() + 4 * worst + 4);
    pixels.erase(pixels.begin() + 4 * worst, pixels.begin() + 4 * worst + 4);
    estimate = EstimatePose(camera, points_robot, pixels, options);
  }
  if (!estimate) return std::nullopt;
  RelativePoseMeasurement measurement;
  measurement.cam = observation.cam;
  measurement.t_ns = observation.t_ns;
  measurement.T_cam_robot = estimate->T_cam_target;
  measurement.covariance = estimate->covariance;
  measurement.rms_px = estimate->rms_px;
  measurement.num_points = estimate->num_points;
  return measurement;
}

}  // namespace camnet
