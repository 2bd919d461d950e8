#include "pipeline/camera_measurer.h"

#include "camnet/calib/calibration_data.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "camnet/geometry/so3.h"

namespace camnet::pipeline_internal {
namespace {

// A = d(fitted T_cam_robot [-] z)/d(intrinsics) at the fit z: the pose fit moves with the
// intrinsics as d xi = -(J^T J)^-1 J^T J_K dK, J = d(residuals)/d(dt, dphi) (the same first-order
// model as EstimatePose's intrinsics term, so A Sigma_K A^T is that term).
Eigen::Matrix<double, 6, kNumIntrinsics> PoseIntrinsicsSensitivity(const CameraModel& camera,
                                                                   const TargetModel& target,
                                                                   const ImageObservation& obs,
                                                                   const Pose3& T_cam_robot) {
  Mat6 information = Mat6::Zero();
  Eigen::Matrix<double, 6, kNumIntrinsics> cross = Eigen::Matrix<double, 6, kNumIntrinsics>::Zero();
  const Mat3 R = T_cam_robot.linear();
  for (const PatchView& patch : MakeTagCalibrationImage(target, obs).patches) {
    for (const Eigen::Vector3d& p : patch.points_target) {
      const Vec3 Rp = R * p;
      Eigen::Vector2d uv;
      Eigen::Matrix<double, 2, 3> J_point;
      Eigen::Matrix<double, 2, kNumIntrinsics> J_params;
      if (!camera.Project(Rp + T_cam_robot.translation(), &uv, &J_point, &J_params)) continue;
      Eigen::Matrix<double, 3, 6> J_pose;
      J_pose << Mat3::Identity(), -Hat(Rp);
      const Eigen::Matrix<double, 2, 6> J = J_point * J_pose;
      information += J.transpose() * J;
      cross += J.transpose() * J_params;
    }
  }
  return -information.ldlt().solve(cross);
}

}  // namespace

CameraMeasurer::CameraMeasurer(const CameraCalibrationOutcome& outcome, const TargetModel& target,
                               const MappingPipelineOptions& options)
    : outcome_(&outcome), target_(&target), with_intrinsics_(options.pose_estimate) {
  if (options.intrinsics_in_measurement_covariance) {
    with_intrinsics_.intrinsics_covariance = outcome.result.intrinsics_covariance;
  }
}

std::optional<CameraMeasurement> CameraMeasurer::Measure(const ImageObservation& observation) {
  const CameraModel& camera = outcome_->result.camera;
  std::optional<RelativePoseMeasurement> z =
      EstimateTargetPose(camera, *target_, observation, with_intrinsics_);
  if (!z) return std::nullopt;
  CameraMeasurement out{*z, Mat6::Zero()};
  if (!with_intrinsics_.intrinsics_covariance) return out;
  PoseEstimateOptions pixels_only = with_intrinsics_;
  pixels_only.intrinsics_covariance.reset();
  const std::optional<RelativePoseMeasurement> z_pixels =
      EstimateTargetPose(camera, *target_, observation, pixels_only);
  if (!z_pixels) return std::nullopt;
  out.shared_covariance = z->covariance - z_pixels->covariance;
  out.shared_covariance = 0.5 * (out.shared_covariance + out.shared_covariance.transpose()).eval();
  const Eigen::Matrix<double, 6, kNumIntrinsics> A =
      PoseIntrinsicsSensitivity(camera, *target_, observation, z->T_cam_robot);
  if (!reference_) {
    reference_ = MeasurementTangentToCameraFrameError(z->T_cam_robot) * A;
    return out;
  }
  const Eigen::Matrix<double, 6, kNumIntrinsics> R_i =
      A - MeasurementTangentToCameraFrameError(z->T_cam_robot).inverse() * *reference_;
  const Mat6 varying = R_i * outcome_->result.intrinsics_covariance * R_i.transpose();
  out.shared_covariance -= 0.5 * (varying + varying.transpose());
  return out;
}

}  // namespace camnet::pipeline_internal
