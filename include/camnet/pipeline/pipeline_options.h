#pragma once
// Settings of the mapping pipeline (mapping_pipeline.h): where detections come from, when a
// camera counts as calibrated, and how each detection becomes a relative-pose measurement.
// YAML loading lives in pipeline_config.h; Validate() says which value is wrong.

#include <cstdint>

#include "camnet/calib/calibration_options.h"
#include "camnet/detection/detector_options.h"

namespace camnet {

enum class DetectionSource {
  kAuto,     // the dataset's detections.csv when present, else detect its images
  kDataset,  // detections.csv only (an error when the dataset has none)
  kImages,   // always run the detector on the images (ignores detections.csv)
};

// A camera found moved becomes camera id + kMovedCameraIdStride from its move on (ids of a
// camera moved twice grow by the stride again).
inline constexpr int kMovedCameraIdStride = 10000;

struct MappingPipelineOptions {
  DetectionSource detection_source = DetectionSource::kAuto;
  DetectorOptions detector;   // used when images are detected
  int detection_workers = 2;  // threads for image detection, >= 1

  // A camera is calibrated from its first `calibration_images` images that show at least
  // `min_calibration_points` target corners (the paper collects 30). >= 3: Zhang's method
  // needs three views of planes (two non-parallel panels per image give more).
  int calibration_images = 30;
  int min_calibration_points = 24;
  // When the calibrator refuses (degenerate views), wait for this many more usable images and
  // try again with all collected so far, at most max_calibration_attempts times in all (>= 1).
  int calibration_retry_images = 30;
  int max_calibration_attempts = 3;
  CalibrationOptions calibration;

  // Each later detection of a calibrated camera becomes z = T_cam_robot with covariance C_w.
  PoseEstimateOptions pose_estimate;
  // Add the intrinsics' uncertainty from the calibration to every C_w
  // (PoseEstimateOptions::intrinsics_covariance), and hand the back-end that part separately
  // (Observation::shared_covariance): it is the same error in every measurement of a camera,
  // which the EKF models as a per-camera bias (EkfOptions::shared_error); see
  // docs/ekf_consistency.md for what each choice does to the NEES.
  bool intrinsics_in_measurement_covariance = true;

  // Place each camera from the robot pose at its first detection instead of at the end of its
  // calibration, when the back-end can hold that pose (Estimator::HoldRobotPose; the EKF
  // clones it): the camera is put in the map from the first detection's measurement, made with
  // the finished calibration, and the last calibration image then updates the robot, which
  // removes the heading drift of the calibration manoeuvre from the camera and the robot.
  // Other back-ends place the camera from the last calibration image.
  bool delayed_camera_placement = true;

  // A detection is applied right after the last odometry record at or before its time; one
  // more than this after that record (ns, >= 0) is dropped and counted, since the robot pose
  // it would be fused with is not the pose it saw. Simulated datasets have an odometry record
  // at every image time, hence 0; set it to about half the odometry period for real logs.
  std::int64_t max_detection_odometry_gap_ns = 0;

  // Moved cameras (docs/reliability.md): a mapped camera is declared moved when at least
  // `move_min_gated` of its latest `move_window` innovations were gated out (r^T S^-1 r above
  // the back-end's gate). Its later detections then belong to a new camera (the id plus
  // kMovedCameraIdStride), placed afresh from them; the old identity keeps the pose before
  // the move. Only back-ends that gate online (the EKF) can tell; the offline smoother is given
  // the EKF's split. move_window 0 (the default) disables the test; else 1 <= move_min_gated <=
  // move_window. Off by default: it needs a filter whose gate rarely fires on clean data, and
  // on the office scenario the EKF gates out most detections of its later laps by itself
  // (docs/reliability.md has the numbers).
  int move_window = 0;
  int move_min_gated = 6;

  // Throws std::invalid_argument naming the first bad field (including the nested options).
  void Validate() const;
};

}  // namespace camnet
