#pragma once
// The mapping pipeline of the paper (docs/pipeline.md) in its batch form, over a whole recorded
// run, for studies and tests that want the stages apart (the commands replay a run through the
// online session instead: camnet/pipeline/run_mapping.h, which gives the same results):
//
//   1. Prepare: the dataset's detections (detections.csv, or its images run through the
//      detector); per camera, intrinsics from its first N usable images (CalibrateCamera); and
//      for every later detection of a calibrated camera, z = T_cam_robot with its covariance C_w
//      (EstimateTargetPose). The calibration-finish time of a camera is the time of the last
//      image its calibration used. This is the session's camera tracker fed every detection.
//   2. Filter: odometry and measurements in time order through an Estimator (the EKF, or the
//      smoother recording the run): Propagate with OdometryModel::IncrementCovariance of the
//      dataset's noise model at every odometry record; a camera's first measurement after its
//      calibration finished puts it in the map (AddCamera), every later one is an Observe. With
//      delayed placement a back-end that can hold the robot pose of a camera's first detection
//      (HoldRobotPose) places the camera from that detection instead, and the first one after
//      calibration is an Observe. The robot pose is recorded at every odometry time (after the
//      detections of that time), every Observe's result is logged, and an odometry-only
//      estimate runs alongside: the same propagation and the same camera placements, never
//      updated (dead reckoning). The session feeds its estimators through the same loop.
//
// Prepare is independent of the back-end, so several back-ends can filter one preparation.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "camnet/calib/camera_calibrator.h"
#include "camnet/core/image_observation.h"
#include "camnet/core/relative_pose_measurement.h"
#include "camnet/estimation/estimator.h"
#include "camnet/io/dataset.h"
#include "camnet/io/results.h"
#include "camnet/pipeline/pipeline_options.h"
#include "camnet/target/target_model.h"

namespace camnet {

// Called on the calling thread as work finishes: stage is "detect", "calibrate" or
// "filter"; done counts up to total.
using PipelineProgress =
    std::function<void(std::string_view stage, std::size_t done, std::size_t total)>;

struct CameraCalibrationOutcome {
  int cam = 0;
  bool calibrated = false;
  int attempts = 0;                  // calibrator runs (0: never enough usable images)
  int num_usable_images = 0;         // images with >= min_calibration_points corners, whole run
  std::int64_t t_calibrated_ns = 0;  // calibration-finish time (meaningful when calibrated)
  CalibrationResult result;          // of the last attempt
  std::string message;               // why not calibrated, or the calibrator's summary
};

// The measurement a camera is placed from with delayed placement
// (MappingPipelineOptions::delayed_camera_placement): its earliest detection that gives a pose,
// measured with the finished calibration.
struct DelayedPlacement {
  RelativePoseMeasurement measurement;
  Mat6 shared_covariance = Mat6::Zero();  // as PreparedRun::measurement_shared_covariance
  std::size_t detection = 0;              // index into PreparedRun::detections
};

struct PreparedRun {
  std::vector<ImageObservation> detections;              // time-ordered (then by camera)
  std::map<int, CameraCalibrationOutcome> calibrations;  // every camera with detections
  // Measurements of calibrated cameras after their calibration-finish time (from it, with
  // delayed placement), time-ordered; measurement_detection[i] indexes the detection
  // measurement i came from, and measurement_shared_covariance[i] is the part of its
  // covariance that comes from the calibration (zero without the intrinsics term).
  std::vector<RelativePoseMeasurement> measurements;
  std::vector<std::size_t> measurement_detection;
  std::vector<Mat6> measurement_shared_covariance;
  // Per camera, with delayed placement, when its earliest measurable detection precedes its
  // calibration-finish time.
  std::map<int, DelayedPlacement> delayed_placements;
  // Identities that are one physical camera (a pass of it, or the camera after a move): id ->
  // the id whose lens (intrinsics) it shares. Empty unless the smoother's move test set it.
  std::map<int, int> same_lens;
  int num_images_detected = 0;     // images run through the detector (0 with detections.csv)
  int num_pose_failures = 0;       // detections of calibrated cameras that gave no pose
  int num_before_calibration = 0;  // detections of a camera before its calibration finished
  double detect_seconds = 0.0;
  double calibrate_seconds = 0.0;
  double measure_seconds = 0.0;
};

struct FilterStatistics {
  int num_odometry = 0;
  int num_cameras_added = 0;
  int num_delayed_placements = 0;  // cameras placed from a held (cloned) robot pose
  int num_observations = 0;        // Observe calls
  int num_accepted = 0;
  int num_rejected = 0;
  int num_dropped_for_gap = 0;                // detections too far after their odometry record
  std::int64_t max_detection_gap_ns = 0;      // largest gap accepted
  std::map<int, std::string> failed_cameras;  // cameras AddCamera refused, with the reason
  int num_camera_moves = 0;                   // cameras found moved (MappingResults::camera_moves)
  double seconds = 0.0;
};

struct MappingRun {
  MappingResults results;
  FilterStatistics statistics;
};

class MappingPipeline {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit MappingPipeline(MappingPipelineOptions options);

  // Stage 1. `dataset_dir` is the folder the dataset was read from: image files are found
  // under it (it may be empty when the dataset has detections and no images are detected).
  // A camera's image size comes from its first PNG's header, or else from the ground truth.
  // Throws ConfigError when the dataset lacks the detections or images the options ask for,
  // std::runtime_error for unreadable images or a camera whose image size is unknown.
  PreparedRun Prepare(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                      const TargetModel& target, const PipelineProgress& progress = {}) const;

  // Stage 1's last step on its own: recomputes run->measurements (and the counts) from
  // run->detections with run->calibrations, e.g. after an experiment replaced the calibrations.
  void MeasureDetections(const TargetModel& target, PreparedRun* run) const;

  // Stage 2. `estimator` must start at the dataset's initial pose and time (InitialTimeNs)
  // with no cameras; `source` names it in the results ("ekf", ...). The preparation must come
  // from the same dataset.
  MappingRun Filter(const Dataset& dataset, const PreparedRun& prepared, Estimator& estimator,
                    const std::string& source, const PipelineProgress& progress = {}) const;

  // Both stages, loading the dataset's target (Dataset::target_config).
  MappingRun Run(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                 Estimator& estimator, const std::string& source,
                 const PipelineProgress& progress = {}) const;

  const MappingPipelineOptions& options() const { return options_; }

 private:
  MappingPipelineOptions options_;
};

// The dataset's detections, time-ordered (then by camera): its detections.csv, or its images run
// through the detector on options.detection_workers threads (per options.detection_source).
// *num_detected counts the images detected (0 with detections.csv). Throws ConfigError when the
// dataset lacks what the options ask for, std::runtime_error for unreadable images.
std::vector<ImageObservation> DatasetDetections(
    const Dataset& dataset, const std::filesystem::path& dataset_dir, const TargetModel& target,
    const MappingPipelineOptions& options, const PipelineProgress& progress, int* num_detected);

// The time of the dataset's initial pose: its first odometry record's (whose increment is
// zero by the format's definition). Throws std::invalid_argument for a dataset without odometry.
std::int64_t InitialTimeNs(const Dataset& dataset);

}  // namespace camnet
