// MappingPipelineOptions::Validate.

#include "camnet/pipeline/pipeline_options.h"

#include <stdexcept>
#include <string>

#include "camnet/core/limits.h"
namespace camnet {
namespace {

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("MappingPipelineOptions::" + field + " " + what);
}

// The nested options name their own field; prefix where they sit.
template <typename Options>
void ValidateNested(const Options& options, const std::string& field) {
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("MappingPipelineOptions::" + field + ": " + e.what());
  }
}

}  // namespace

void MappingPipelineOptions::Validate() const {
  Require(detection_workers >= 1 && detection_workers <= limits::kMaxThreads, "detection_workers",
          "must be in [1, " + std::to_string(limits::kMaxThreads) + "] (threads), got " +
              std::to_string(detection_workers));
  Require(calibration_images <= limits::kMaxCalibrationImages, "calibration_images",
          "must be <= " + std::to_string(limits::kMaxCalibrationImages) + ", got " +
              std::to_string(calibration_images));
  Require(calibration_retry_images <= limits::kMaxCalibrationImages, "calibration_retry_images",
          "must be <= " + std::to_string(limits::kMaxCalibrationImages) + ", got " +
              std::to_string(calibration_retry_images));
  Require(max_calibration_attempts <= 1000, "max_calibration_attempts",
          "must be <= 1000, got " + std::to_string(max_calibration_attempts));
  Require(
      calibration_images >= 3, "calibration_images",
      "must be >= 3 (Zhang's method needs three views), got " + std::to_string(calibration_images));
  Require(min_calibration_points >= 4, "min_calibration_points",
          "must be >= 4, got " + std::to_string(min_calibration_points));
  Require(calibration_retry_images >= 1, "calibration_retry_images",
          "must be >= 1, got " + std::to_string(calibration_retry_images));
  Require(max_calibration_attempts >= 1, "max_calibration_attempts",
          "must be >= 1, got " + std::to_string(max_calibration_attempts));
  Require(max_detection_odometry_gap_ns >= 0, "max_detection_odometry_gap_ns",
          "must be >= 0, got " + std::to_string(max_detection_odometry_gap_ns));
  Require(move_window >= 0 && move_window <= 1000, "move_window",
          "must be in [0, 1000], got " + std::to_string(move_window));
  Require(move_window == 0 || (move_min_gated >= 1 && move_min_gated <= move_window),
          "move_min_gated", "must be in [1, move_window], got " + std::to_string(move_min_gated));
  ValidateNested(detector, "detector");
  ValidateNested(calibration, "calibration");
  ValidateNested(pose_estimate, "pose_estimate");
}

}  // namespace camnet
