#include "camnet/pipeline/run_mapping.h"

#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

#include "camnet/pipeline/ekf_ground_truth.h"

namespace camnet {
namespace {

double SecondsSinceStart(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

MappingOutcome RunMapping(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                          const SessionOptions& options, bool smooth,
                          const PipelineProgress& progress) {
  MappingOutcome out;
  SessionSetup setup = SessionSetupOf(dataset, dataset_dir);
  auto start = std::chrono::steady_clock::now();
  const std::vector<ImageObservation> detections =
      DatasetDetections(dataset, dataset_dir, *setup.target, options.config.pipeline, progress,
                        &out.num_images_detected);
  out.detect_seconds = SecondsSinceStart(start);

  start = std::chrono::steady_clock::now();
  SessionOptions session_options = options;
  if ((session_options.config.ekf.truth_jacobians || session_options.ekf_linearity_probe) &&
      !session_options.ekf_truth) {
    if (!dataset.groundtruth) {
      throw std::invalid_argument(
          "the ideal EKF (ekf truth_jacobians) and the EKF's linearity probe need the dataset's "
          "ground truth, and " +
          dataset.name + " has none");
    }
    session_options.ekf_truth = EkfTruthFromGroundTruth(*dataset.groundtruth);
  }
  MappingSession session(std::move(setup), std::move(session_options));
  std::size_t next = 0;
  const std::size_t n = dataset.odometry.size();
  for (std::size_t k = 0; k < n; ++k) {
    const OdometryRecord& record = dataset.odometry[k];
    // Detections before this record's time belong to the previous one.
    for (; next < detections.size() && detections[next].t_ns < record.t_ns; ++next) {
      session.AddDetections(detections[next]);
    }
    session.AddOdometry(record);
    if (progress && (k + 1 == n || k % 1024 == 0)) progress("filter", k + 1, n);
  }
  for (; next < detections.size(); ++next) session.AddDetections(detections[next]);
  out.replay_seconds = SecondsSinceStart(start);
  out.session = session.Finish(smooth, progress);
  return out;
}

}  // namespace camnet
