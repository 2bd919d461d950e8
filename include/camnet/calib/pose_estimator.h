#pragma once
// The metric measurement of the target in a calibrated camera: T_cam_target from every visible
// target point of one image (PnP for the start, then Levenberg-Marquardt on the reprojection
// error with the intrinsics fixed) and its 6x6 covariance in the ⊞ convention of
// camnet/geometry/pose3.h, (J^T J)^-1 sigma^2 with J = d(residuals)/d(dt, dphi), optionally plus
// the intrinsics' contribution. For the robot's tag target the target frame is the robot frame,
// so this is the EKF's z = T_cam_robot and its noise C_omega.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "camnet/calib/calibration_options.h"
#include "camnet/camera/camera_model.h"
#include "camnet/core/image_observation.h"
#include "camnet/core/relative_pose_measurement.h"
#include "camnet/target/target_model.h"

namespace camnet {

struct TargetPoseEstimate {
  Eigen::Isometry3d T_cam_target = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  double rms_px = 0.0;
  int num_points = 0;
};

// From explicit correspondences (target-frame points and their pixels). Returns nullopt when
// there are fewer than options.min_points points, PnP fails, the target ends up behind the
// camera, the fit's RMS exceeds options.max_rms_px, or the pose is not observable (singular
// J^T J, e.g. collinear points). Throws std::invalid_argument for mismatched sizes, an invalid
// camera or invalid options.
std::optional<TargetPoseEstimate> EstimatePose(const CameraModel& camera,
                                               const std::vector<Eigen::Vector3d>& points_target,
                                               const std::vector<Eigen::Vector2d>& pixels,
                                               const PoseEstimateOptions& options);

// From one image's tag detections: all corners of the tags that are on the target (unknown and
// duplicated ids are ignored, as in MakeTagCalibrationImage). cam and t_ns are copied from the
// observation.
std::optional<RelativePoseMeasurement> EstimateTargetPose(const CameraModel& camera,
                                                          const TargetModel& target,
                                                          const ImageObservation& observation,
                                                          const PoseEstimateOptions& options);

}  // namespace camnet
