#pragma once
// The one way a recorded run is mapped, for `camnet map`, `camnet compare` and the experiments:
// the dataset's events replayed through a MappingSession (camnet/pipeline/mapping_session.h)
// in time order (odometry first at equal times): its odometry, and its detections
// (detections.csv, or its images detected first on the pipeline's detection workers, which
// gives the same detections as detecting each image when it comes). Then the session's
// Finish: the EKF's run and, when asked, the offline refinement by the smoother.

#include <filesystem>

#include "camnet/io/dataset.h"
#include "camnet/pipeline/mapping_session.h"

namespace camnet {

struct MappingOutcome {
  SessionResults session;
  int num_images_detected = 0;  // images run through the detector (0 with detections.csv)
  double detect_seconds = 0.0;
  double replay_seconds = 0.0;  // calibration, measurements and the EKF, event by event
};

// `dataset_dir` is where the dataset's images are (may be empty with detections.csv). With
// options.config.ekf.truth_jacobians (the ideal EKF) and no options.ekf_truth, the EKF
// linearizes at the dataset's ground truth (std::invalid_argument when it has none). Throws
// what DatasetDetections and the session throw (ConfigError for a dataset that lacks what the
// options ask for, std::invalid_argument for time going backwards).
MappingOutcome RunMapping(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                          const SessionOptions& options, bool smooth,
                          const PipelineProgress& progress = {});

}  // namespace camnet
