#pragma once
// The per-camera state machine of the mapping pipeline (camnet/pipeline/camera_status.h): one
// image's detections at a time, in time order, it collects each camera's calibration images,
// calibrates the camera from its first N usable ones (retrying with more after a refusal), then
// measures every later detection. It keeps the run's record (PreparedRun) as it goes. The batch
// preparation (MappingPipeline::Prepare) is this tracker fed a whole dataset; the online
// session feeds it live.

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "camnet/io/png.h"
#include "camnet/pipeline/camera_status.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "pipeline/camera_measurer.h"

namespace camnet::pipeline_internal {

// A camera's image size, asked for when it is first calibrated (may throw).
using ImageSizeLookup = std::function<ImageSize(int cam)>;

class CameraTracker {
 public:
  // `target` must outlive the tracker. `known_intrinsics` (optional) replaces a camera's
  // calibrated model with the given one, its uncertainty zero: for studies that take the
  // calibration's error out (the calibration still runs, for its timing).
  CameraTracker(const TargetModel& target, const MappingPipelineOptions& options,
                ImageSizeLookup image_size, std::map<int, CameraModel> known_intrinsics = {});

  // What one image's detections did.
  struct Step {
    std::size_t detection = 0;  // its index in Log().detections (arrival order)
    // The camera's first detection that can give a pose, before it is calibrated: the moment
    // a back-end that places cameras late (delayed placement) holds the robot pose.
    bool first_pose_sighting = false;
    bool calibrated_now = false;
    // With delayed placement, set when the camera was calibrated now: the measurement the
    // camera is placed from (its earliest detection that gives a pose), or nullopt when none
    // did. `placement_detection` is that detection's index.
    std::optional<CameraMeasurement> placement;
    std::size_t placement_detection = 0;
    // This detection's measurement, once its camera is calibrated (nullopt otherwise, or when
    // it gives no pose).
    std::optional<CameraMeasurement> measurement;
  };
  // Throws std::invalid_argument when time goes backwards (before the previous call's time),
  // and what the image size lookup throws.
  Step Add(const ImageObservation& observation);

  // The camera's status (unseen for a camera never detected). kMapped is never set here: the
  // session knows when the estimator placed a camera.
  CameraStatus Status(int cam) const;
  std::vector<int> Cameras() const;  // every camera detected so far, ascending

  // The run so far: detections in arrival order, one calibration outcome per camera detected
  // (cameras still collecting get the batch's messages: "only 12 images ...", "calibration
  // refused after 1 attempt(s): ..."), measurements and counts.
  const PreparedRun& Log() const { return log_; }
  // The same, finished as the batch preparation would give it: detections sorted by time, then
  // camera (measurement_detection and placements re-indexed), every camera's outcome final.
  PreparedRun FinishedLog() const;

  const CameraCalibrationOutcome& Outcome(int cam) const { return log_.calibrations.at(cam); }

 private:
  struct Camera {
    CameraState state = CameraState::kCollecting;
    std::vector<std::size_t> detections;  // with tags, arrival order
    std::int64_t t_first_seen_ns = 0;
    bool pose_sighting_seen = false;
    int next_attempt_images = 0;  // usable images at which the next calibration runs
    std::optional<CameraMeasurer> measurer;
  };
  void TryCalibrate(int cam, Camera& camera, Step* step);

  const TargetModel* target_;
  MappingPipelineOptions options_;
  ImageSizeLookup image_size_;
  std::map<int, CameraModel> known_intrinsics_;
  std::map<int, Camera> cameras_;
  PreparedRun log_;
  std::int64_t t_latest_ns_ = 0;
  bool any_ = false;
};

}  // namespace camnet::pipeline_internal
