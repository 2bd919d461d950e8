#pragma once
// Calibrates one camera from images of a known rigid point target (calibration_data.h):
//   1. a homography per planar view (image, patch) with enough points, Zhang's closed form on
//      all of them (zhang_intrinsics.h), and a first target pose per image (the best view's
//      homography pose, refined by PnP on all the image's points);
//   2. one Ceres problem over the intrinsics, the free distortion coefficients and one target
//      pose per image, every visible point of every patch together (the target is rigid), with
//      a Huber loss;
//   3. the intrinsics' covariance from ceres::Covariance, and the degeneracy tests of
//      CalibrationOptions. Input that cannot determine the intrinsics is refused, never
//      returned as a calibration.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "camnet/calib/calibration_data.h"
#include "camnet/calib/calibration_options.h"
#include "camnet/camera/camera_model.h"

namespace camnet {

enum class CalibrationStatus {
  kCalibrated,
  kRefused,  // the data cannot determine the intrinsics; `message` says why
};

// The numbers the degeneracy decision is made from (reported either way).
struct CalibrationConditioning {
  int num_views = 0;  // planar views (image, patch) that entered Zhang's system
  Eigen::Matrix<double, 5, 1> zhang_singular_values = Eigen::Matrix<double, 5, 1>::Zero();
  double zhang_null_space_ratio = 1.0;  // sigma5 / sigma4
  double zhang_relative_sigma4 = 0.0;   // sigma4 / sigma1
  // How far apart the orientations of the planar views are (degrees): 2 asin(sqrt(lambda2)) with
  // lambda2 the middle eigenvalue of the mean n n^T over the views' plane normals in the camera
  // (from the refined poses). Two equally often seen orientations give the angle between them;
  // parallel planes give 0.
  double plane_orientation_spread_deg = 0.0;
  double relative_focal_std = 0.0;   // max(std fx / fx, std fy / fy)
  double principal_point_std = 0.0;  // max(std cx, std cy) / mean focal length
  double corner_std_px = 0.0;        // max over image corners of the projection std (px)
};

struct CalibratedImage {
  std::size_t index = 0;  // position in CalibrationData::images
  std::int64_t t_ns = 0;
  Eigen::Isometry3d T_cam_target = Eigen::Isometry3d::Identity();
  double rms_px = 0.0;  // sqrt(mean |e|^2) over this image's points
  int num_points = 0;
};

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::kRefused;
  std::string message;  // the refusal reason, or a one-line summary
  CameraModel camera;   // meaningful only when calibrated
  IntrinsicsVector param_std = IntrinsicsVector::Zero();  // 1 sigma, 0 for fixed parameters
  Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics> intrinsics_covariance =
      Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>::Zero();
  // The sigma the unit-weight covariance was scaled with (px): the residual estimate s or the
  // known pixel sigma, per CalibrationOptions::covariance_scaling.
  double sigma_px = 0.0;
  double rms_px = 0.0;  // sqrt(sum |e|^2 / N) over all points (OpenCV's definition)
  int num_points = 0;
  std::vector<CalibratedImage> images;      // images that took part, in input order
  std::vector<std::size_t> skipped_images;  // too few points to place the target
  CalibrationConditioning conditioning;
  int iterations = 0;

  bool ok() const { return status == CalibrationStatus::kCalibrated; }
};

// Never throws for degenerate data (that is a refusal); throws std::invalid_argument for
// malformed input (see CalibrationData::Validate) or invalid options.
CalibrationResult CalibrateCamera(const CalibrationData& data, const CalibrationOptions& options);

}  // namespace camnet
