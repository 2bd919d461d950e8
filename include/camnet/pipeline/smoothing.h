#pragma once
// The offline refinement of a recorded run (DESIGN §4, issue 6): the mapping pipeline's
// preparation fed to the camera-network smoother, one Solve over the whole history, and the
// answer in the same results layout as the filter's, so `camnet map --backend smoother`,
// `camnet compare` and the experiments share one code path.
//
// Offline, every image of a calibrated camera is a measurement, including the images it was
// calibrated from: the robot's motion during the calibration manoeuvre (several turns in front
// of the camera) is then observed instead of dead-reckoned, which an online filter cannot do
// because the camera is not calibrated yet when those images arrive.

#include <cstdint>
#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/io/dataset.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/target/target_model.h"

namespace camnet {

// The smoother settings `camnet map --backend smoother` uses unless told otherwise: corner
// residuals, every odometry step a pose, intrinsics refined jointly (kFree).
SmootherOptions OfflineSmootherOptions();

struct SmoothingOptions {
  SmootherOptions smoother = OfflineSmootherOptions();
  // Also measure the images each camera was calibrated from (see above). With it, the
  // intrinsics are best left kFree: the calibrator's prior comes from the same images, and
  // kFreeWithPrior would count them twice.
  bool use_calibration_images = true;
  void Validate() const { smoother.Validate(); }
};

struct SmoothingRun {
  MappingRun run;  // the smoothed estimate, with the filter pass's dead reckoning
  SmootherSummary summary;
  // The relative-pose measurements fed to the smoother (their detections' corners, in corner
  // mode), time-ordered.
  std::vector<RelativePoseMeasurement> measurements;
  int num_measurements = 0;
  double seconds = 0.0;  // recording + solve + covariances
};

// `prepared` must come from pipeline.Prepare on this dataset. Sets each calibrated camera's
// intrinsics prior (used only with kFreeWithPrior). Throws what NetworkSmoother throws for
// invalid options; a solve that Ceres could not finish is reported in summary.usable, with the
// estimate then at its initialization.
SmoothingRun RunSmoothing(const MappingPipeline& pipeline, const Dataset& dataset,
                          const PreparedRun& prepared, const TargetModel& target,
                          const SmoothingOptions& options, const PipelineProgress& progress = {});

// The preparation with every detection of a calibrated camera measured, the calibration
// images included (what an offline back-end can use).
PreparedRun WithCalibrationImagesMeasured(const MappingPipeline& pipeline,
                                          const TargetModel& target, PreparedRun prepared);

}  // namespace camnet
