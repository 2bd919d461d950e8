#include "camnet/calib/calibration_options.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "camnet/core/limits.h"

namespace camnet {
namespace {

void Require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument(what);
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void CalibrationOptions::Validate() const {
  Require(std::isfinite(huber_scale_px), "CalibrationOptions: huber_scale_px must be finite");
  Require(min_points_per_view >= 4,
          "CalibrationOptions: min_points_per_view must be >= 4 (a homography needs 4 points), "
          "got " +
              std::to_string(min_points_per_view));
  Require(max_iterations > 0 && max_iterations <= limits::kMaxIterations,
          "CalibrationOptions: max_iterations must be in [1, " +
              std::to_string(limits::kMaxIterations) + "], got " + std::to_string(max_iterations));
  Require(Positive(pixel_sigma_px), "CalibrationOptions: pixel_sigma_px must be positive");
  Require(std::isfinite(min_zhang_relative_sigma4) && min_zhang_relative_sigma4 >= 0.0 &&
              min_zhang_relative_sigma4 < 1.0,
          "CalibrationOptions: min_zhang_relative_sigma4 must be in [0, 1)");
  Require(std::isfinite(min_plane_orientation_spread_deg) &&
              min_plane_orientation_spread_deg >= 0.0 && min_plane_orientation_spread_deg < 90.0,
          "CalibrationOptions: min_plane_orientation_spread_deg must be in [0, 90)");
  Require(Positive(max_relative_focal_std),
          "CalibrationOptions: max_relative_focal_std must be positive");
  Require(Positive(max_principal_point_std),
          "CalibrationOptions: max_principal_point_std must be positive");
  Require(std::isfinite(max_corner_std_px) && max_corner_std_px >= 0.0,
          "CalibrationOptions: max_corner_std_px must be >= 0 (0 disables the test)");
}

void PoseEstimateOptions::Validate() const {
  Require(min_points >= 4,
          "PoseEstimateOptions: min_points must be >= 4, got " + std::to_string(min_points));
  Require(Positive(max_rms_px), "PoseEstimateOptions: max_rms_px must be positive");
  Require(std::isfinite(huber_scale_px), "PoseEstimateOptions: huber_scale_px must be finite");
  Require(max_iterations > 0 && max_iterations <= limits::kMaxIterations,
          "PoseEstimateOptions: max_iterations must be in [1, " +
              std::to_string(limits::kMaxIterations) + "], got " + std::to_string(max_iterations));
  Require(Positive(pixel_sigma_px), "PoseEstimateOptions: pixel_sigma_px must be positive");
  Require(max_outlier_tags >= 0 && max_outlier_tags <= 100,
          "PoseEstimateOptions: max_outlier_tags must be in [0, 100], got " +
              std::to_string(max_outlier_tags));
  if (intrinsics_covariance) {
    const auto& C = *intrinsics_covariance;
    Require(C.allFinite(), "PoseEstimateOptions: intrinsics_covariance is not finite");
    Require((C - C.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + C.cwiseAbs().maxCoeff()),
            "PoseEstimateOptions: intrinsics_covariance is not symmetric");
    Require(C.diagonal().minCoeff() >= 0.0,
            "PoseEstimateOptions: intrinsics_covariance has a negative variance");
  }
}

}  // namespace camnet
