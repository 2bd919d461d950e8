#pragma once
// Turns one calibrated camera's detections into relative-pose measurements
// (camnet/pipeline/mapping_pipeline.h, stage 1's last step): z = T_cam_robot with its C_w, and
// the part of C_w the camera's calibration error puts into every one of its measurements alike
// (Observation::shared_covariance). Both the batch re-measurement (MeasureDetections) and the
// online session measure through this class, so they give the same bytes.

#include <optional>

#include "camnet/calib/pose_estimator.h"
#include "camnet/core/image_observation.h"
#include "camnet/core/relative_pose_measurement.h"
#include "camnet/geometry/types.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/target/target_model.h"

namespace camnet::pipeline_internal {

struct CameraMeasurement {
  RelativePoseMeasurement z;
  Mat6 shared_covariance = Mat6::Zero();
};

class CameraMeasurer {
 public:
  // `outcome` must be calibrated; `target` must outlive the measurer.
  CameraMeasurer(const CameraCalibrationOutcome& outcome, const TargetModel& target,
                 const MappingPipelineOptions& options);

  // The measurement of one detection of this camera, or nullopt when it gives no pose
  // (EstimateTargetPose). The calibration's error in measurement i is A_i dK. The camera's
  // bias (the EKF's model of it) is the part that the camera's first measurement's error
  // A_0 dK explains as one constant rigid error of the camera frame, N_i^-1 N_0 A_0 dK in
  // measurement i's tangent; what is left, (A_i - N_i^-1 N_0 A_0) dK, differs from image to
  // image and stays in the per-detection noise: shared_i = C_full - C_pixels - R_i Sigma_K
  // R_i^T with R_i that difference. The first call that gives a pose is measurement 0.
  std::optional<CameraMeasurement> Measure(const ImageObservation& observation);

 private:
  const CameraCalibrationOutcome* outcome_;
  const TargetModel* target_;
  // The pose options with the calibration's intrinsics covariance when C_w carries it
  // (MappingPipelineOptions::intrinsics_in_measurement_covariance).
  PoseEstimateOptions with_intrinsics_;
  // N_0 A_0 of the camera's first measurement, once there is one.
  std::optional<Eigen::Matrix<double, 6, kNumIntrinsics>> reference_;
};

}  // namespace camnet::pipeline_internal
