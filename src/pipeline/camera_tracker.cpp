#include "pipeline/camera_tracker.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "camnet/calib/calibration_data.h"

namespace camnet::pipeline_internal {
namespace {

int NumTargetCorners(const TargetModel& target, const ImageObservation& observation) {
  return static_cast<int>(MakeTagCalibrationImage(target, observation).NumPoints());
}

std::string TooFewImages(int usable, const MappingPipelineOptions& options) {
  return "only " + std::to_string(usable) +
         " images with >= " + std::to_string(options.min_calibration_points) +
         " target corners (needs " + std::to_string(options.calibration_images) + ")";
}

std::string RefusedAfter(const CameraCalibrationOutcome& outcome) {
  return "calibration refused after " + std::to_string(outcome.attempts) +
         " attempt(s): " + outcome.result.message;
}

}  // namespace

CameraTracker::CameraTracker(const TargetModel& target, const MappingPipelineOptions& options,
                             ImageSizeLookup image_size,
                             std::map<int, CameraModel> known_intrinsics)
    : target_(&target),
      options_(options),
      image_size_(std::move(image_size)),
      known_intrinsics_(std::move(known_intrinsics)) {
  options_.Validate();
}

CameraTracker::Step CameraTracker::Add(const ImageObservation& observation) {
  if (any_ && observation.t_ns < t_latest_ns_) {
    throw std::invalid_argument("detections of camera " + std::to_string(observation.cam) + " at " +
                                std::to_string(observation.t_ns) +
                                " ns: time goes backwards (latest " + std::to_string(t_latest_ns_) +
                                " ns)");
  }
  any_ = true;
  t_latest_ns_ = observation.t_ns;
  Step step;
  step.detection = log_.detections.size();
  log_.detections.push_back(observation);
  if (observation.tags.empty()) return step;

  const int cam = observation.cam;
  auto [it, is_new] = cameras_.try_emplace(cam);
  Camera& camera = it->second;
  CameraCalibrationOutcome& outcome = log_.calibrations[cam];
  if (is_new) {
    outcome.cam = cam;
    camera.t_first_seen_ns = observation.t_ns;
    camera.next_attempt_images = options_.calibration_images;
    outcome.message = TooFewImages(0, options_);
  }
  camera.detections.push_back(step.detection);
  const int corners = NumTargetCorners(*target_, observation);
  if (corners >= options_.min_calibration_points) ++outcome.num_usable_images;

  switch (camera.state) {
    case CameraState::kCollecting:
      if (!camera.pose_sighting_seen && corners >= options_.pose_estimate.min_points) {
        camera.pose_sighting_seen = true;
        step.first_pose_sighting = true;
      }
      TryCalibrate(cam, camera, &step);
      break;
    case CameraState::kCalibrated: {
      // The first detection after the calibration's last image (delayed placement: that image
      // too, TryCalibrate measures it).
      step.measurement = camera.measurer->Measure(observation);
      if (step.measurement) {
        log_.measurements.push_back(step.measurement->z);
        log_.measurement_detection.push_back(step.detection);
        log_.measurement_shared_covariance.push_back(step.measurement->shared_covariance);
      } else {
        ++log_.num_pose_failures;
      }
      break;
    }
    default:
      break;  // refused: its detections are kept in the record, nothing more
  }
  return step;
}

void CameraTracker::TryCalibrate(int cam, Camera& camera, Step* step) {
  CameraCalibrationOutcome& outcome = log_.calibrations.at(cam);
  if (outcome.attempts == 0) outcome.message = TooFewImages(outcome.num_usable_images, options_);
  if (outcome.num_usable_images < camera.next_attempt_images) return;

  const ImageSize size = image_size_(cam);
  std::vector<ImageObservation> mine;
  mine.reserve(camera.detections.size());
  for (std::size_t i : camera.detections) mine.push_back(log_.detections[i]);
  const CalibrationData data =
      MakeTagCalibrationData(*target_, mine, cam, size.width, size.height,
                             camera.next_attempt_images, options_.min_calibration_points);
  ++outcome.attempts;
  outcome.result = CalibrateCamera(data, options_.calibration);
  outcome.message = outcome.result.message;
  if (!outcome.result.ok()) {
    if (outcome.attempts >= options_.max_calibration_attempts) {
      camera.state = CameraState::kRefused;
    } else {
      camera.next_attempt_images += options_.calibration_retry_images;
    }
    outcome.message = RefusedAfter(outcome);
    return;
  }
  outcome.calibrated = true;
  outcome.t_calibrated_ns = data.images.back().t_ns;
  if (const auto known = known_intrinsics_.find(cam); known != known_intrinsics_.end()) {
    outcome.result.camera = known->second;
    outcome.result.param_std.setZero();
    outcome.result.intrinsics_covariance.setZero();
  }
  camera.state = CameraState::kCalibrated;
  camera.measurer.emplace(outcome, *target_, options_);
  step->calibrated_now = true;

  // The images before the calibration's last one are not measurements; with delayed
  // placement the earliest that gives a pose places the camera, and the last one is measured.
  const bool delayed = options_.delayed_camera_placement;
  for (std::size_t i : camera.detections) {
    const ImageObservation& earlier = log_.detections[i];
    const bool last = earlier.t_ns >= outcome.t_calibrated_ns;
    if (last && delayed) break;
    ++log_.num_before_calibration;
    if (delayed && !step->placement) {
      if (auto z = camera.measurer->Measure(earlier)) {
        step->placement = std::move(z);
        step->placement_detection = i;
        log_.delayed_placements[cam] =
            DelayedPlacement{step->placement->z, step->placement->shared_covariance, i};
      }
    }
    if (last) break;
  }
  if (!delayed) return;
  step->measurement = camera.measurer->Measure(log_.detections[step->detection]);
  if (step->measurement) {
    log_.measurements.push_back(step->measurement->z);
    log_.measurement_detection.push_back(step->detection);
    log_.measurement_shared_covariance.push_back(step->measurement->shared_covariance);
  } else {
    ++log_.num_pose_failures;
  }
}

CameraStatus CameraTracker::Status(int cam) const {
  CameraStatus status;
  status.cam = cam;
  const auto it = cameras_.find(cam);
  if (it == cameras_.end()) {
    status.message = "not seen yet";
    return status;
  }
  const CameraCalibrationOutcome& outcome = log_.calibrations.at(cam);
  status.state = it->second.state;
  status.num_detections = static_cast<int>(it->second.detections.size());
  status.num_usable_images = outcome.num_usable_images;
  status.attempts = outcome.attempts;
  status.t_first_seen_ns = it->second.t_first_seen_ns;
  status.t_calibrated_ns = outcome.calibrated ? outcome.t_calibrated_ns : 0;
  status.message = outcome.message;
  return status;
}

std::vector<int> CameraTracker::Cameras() const {
  std::vector<int> cams;
  for (const auto& [cam, camera] : cameras_) cams.push_back(cam);
  return cams;
}

PreparedRun CameraTracker::FinishedLog() const {
  PreparedRun run = log_;
  // Detections by (time, camera), stably: the batch order; indices follow them.
  std::vector<std::size_t> order(run.detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const ImageObservation& x = log_.detections[a];
    const ImageObservation& y = log_.detections[b];
    return x.t_ns != y.t_ns ? x.t_ns < y.t_ns : x.cam < y.cam;
  });
  std::vector<std::size_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    new_index[order[k]] = k;
    run.detections[k] = log_.detections[order[k]];
  }
  // Measurements in the order of their detections.
  std::vector<std::size_t> by_detection(run.measurements.size());
  std::iota(by_detection.begin(), by_detection.end(), std::size_t{0});
  std::stable_sort(by_detection.begin(), by_detection.end(), [&](std::size_t a, std::size_t b) {
    return new_index[log_.measurement_detection[a]] < new_index[log_.measurement_detection[b]];
  });
  for (std::size_t k = 0; k < by_detection.size(); ++k) {
    const std::size_t from = by_detection[k];
    run.measurements[k] = log_.measurements[from];
    run.measurement_detection[k] = new_index[log_.measurement_detection[from]];
    run.measurement_shared_covariance[k] = log_.measurement_shared_covariance[from];
  }
  for (auto& [cam, placement] : run.delayed_placements) {
    placement.detection = new_index[placement.detection];
  }
  return run;
}

}  // namespace camnet::pipeline_internal
