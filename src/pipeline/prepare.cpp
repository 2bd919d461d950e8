// Stage 1 of the mapping pipeline: detections, per-camera calibration, and the relative-pose
// measurement of every later detection (camnet/pipeline/mapping_pipeline.h).

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/detection/batch_detection.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "pipeline/camera_measurer.h"
#include "pipeline/camera_tracker.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<ImageObservation> ByTimeThenCamera(std::vector<ImageObservation> detections) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const ImageObservation& a, const ImageObservation& b) {
                     return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.cam < b.cam;
                   });
  return detections;
}

}  // namespace

std::vector<ImageObservation> DatasetDetections(const Dataset& dataset, const fs::path& dataset_dir,
                                                const TargetModel& target,
                                                const MappingPipelineOptions& options,
                                                const PipelineProgress& progress,
                                                int* num_detected) {
  const bool have_csv = dataset.detections.has_value();
  bool have_images = false;
  for (const auto& [cam, records] : dataset.images) have_images |= !records.empty();
  const bool use_images = options.detection_source == DetectionSource::kImages ||
                          (options.detection_source == DetectionSource::kAuto && !have_csv);
  *num_detected = 0;
  if (!use_images) {
    if (!have_csv) {
      throw ConfigError("dataset '" + dataset.name +
                        "' has no detections.csv (detection_source: dataset)");
    }
    return ByTimeThenCamera(*dataset.detections);
  }
  if (!have_images || dataset_dir.empty()) {
    throw ConfigError("dataset '" + dataset.name + "' has " +
                      (have_images ? "images but no folder to read them from"
                                   : "neither detections.csv nor images") +
                      ": nothing to detect");
  }
  std::vector<ImageJob> jobs;
  for (const auto& [cam, records] : dataset.images) {
    for (const ImageRecord& r : records)
      jobs.push_back({cam, r.t_ns, ImagePath(dataset_dir, cam, r)});
  }
  DetectionProgress on_progress;
  if (progress) {
    on_progress = [&](std::size_t done, std::size_t total) { progress("detect", done, total); };
  }
  const std::vector<DetectionResult> results =
      DetectImageFiles(jobs, options.detector, &target, options.detection_workers, on_progress);
  *num_detected = static_cast<int>(jobs.size());
  return ByTimeThenCamera(TimeOrderedObservations(results));
}

PreparedRun MappingPipeline::Prepare(const Dataset& dataset, const fs::path& dataset_dir,
                                     const TargetModel& target,
                                     const PipelineProgress& progress) const {
  auto start = std::chrono::steady_clock::now();
  int num_detected = 0;
  const std::vector<ImageObservation> detections =
      DatasetDetections(dataset, dataset_dir, target, options_, progress, &num_detected);
  const double detect_seconds = SecondsSince(start);

  // The online session's camera tracker, fed the whole run.
  start = std::chrono::steady_clock::now();
  pipeline_internal::CameraTracker tracker(
      target, options_, [&](int cam) { return CameraImageSize(dataset, dataset_dir, cam); });
  for (const ImageObservation& observation : detections) tracker.Add(observation);
  PreparedRun run = tracker.FinishedLog();
  run.num_images_detected = num_detected;
  run.detect_seconds = detect_seconds;
  run.calibrate_seconds = SecondsSince(start);
  if (progress) progress("calibrate", run.calibrations.size(), run.calibrations.size());
  return run;
}

void MappingPipeline::MeasureDetections(const TargetModel& target, PreparedRun* run) const {
  run->measurements.clear();
  run->measurement_detection.clear();
  run->measurement_shared_covariance.clear();
  run->delayed_placements.clear();
  run->num_pose_failures = 0;
  run->num_before_calibration = 0;
  const auto start = std::chrono::steady_clock::now();
  std::map<int, pipeline_internal::CameraMeasurer> measurers;
  for (const auto& [cam, outcome] : run->calibrations) {
    if (outcome.calibrated) measurers.try_emplace(cam, outcome, target, options_);
  }
  for (std::size_t i = 0; i < run->detections.size(); ++i) {
    const ImageObservation& obs = run->detections[i];
    const auto measurer = measurers.find(obs.cam);
    if (measurer == measurers.end() || obs.tags.empty()) continue;
    const CameraCalibrationOutcome& outcome = run->calibrations.at(obs.cam);
    // With delayed placement the last calibration image is a measurement too: it ties the
    // robot after the calibration manoeuvre to the camera placed before it.
    const bool measured = options_.delayed_camera_placement ? obs.t_ns >= outcome.t_calibrated_ns
                                                            : obs.t_ns > outcome.t_calibrated_ns;
    if (!measured) {
      ++run->num_before_calibration;
      if (options_.delayed_camera_placement && run->delayed_placements.count(obs.cam) == 0) {
        if (const auto z = measurer->second.Measure(obs)) {
          run->delayed_placements[obs.cam] = DelayedPlacement{z->z, z->shared_covariance, i};
        }
      }
      continue;
    }
    const auto z = measurer->second.Measure(obs);
    if (!z) {
      ++run->num_pose_failures;
      continue;
    }
    run->measurements.push_back(z->z);
    run->measurement_detection.push_back(i);
    run->measurement_shared_covariance.push_back(z->shared_covariance);
  }
  run->measure_seconds = SecondsSince(start);
}

}  // namespace camnet
