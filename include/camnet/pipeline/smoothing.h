#pragma once
// The offline refinement of a recorded run (docs/smoother_network.md): the mapping pipeline's
// preparation fed to the camera-network smoother, one Solve over the whole history, and the
// answer in the same results layout as the filter's, so `camnet map --backend smoother`,
// `camnet compare` and the experiments share one code path.
//
// Offline, every image of a calibrated camera is a measurement, including the images it was
// calibrated from: the robot's motion during the calibration manoeuvre (several turns in front
// of the camera) is then observed instead of dead-reckoned, which an online filter cannot do
// because the camera is not calibrated yet when those images arrive.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/io/dataset.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/pipeline/smoother_move_test.h"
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
  // When RunSmoothing is given a filter's estimate of the run, also solve from that estimate
  // ("filter") and from its chordal re-initialization ("chordal": the camera-network pose
  // graph's rotations solved globally first, then its translations), and keep the start that
  // reaches the lowest cost. The three starts solve side by side. The default start alone
  // (odometry relocalized at the cameras, then the pose graph) stalls in a wrong basin on some
  // office runs, more often the larger the odometry noise (docs/filter_vs_smoother.md).
  bool alternative_starts = true;
  // Also compute the joint covariance of every camera pose (SmoothingRun::
  // camera_joint_covariance), for consistency checks of the whole map. One more
  // ceres::Covariance after the solve (up to about 0.5 s on an office run;
  // docs/smoother_network.md, Covariances).
  bool joint_camera_covariance = false;
  // The moved-camera test on per-pass poses (smoother_move_test.h; off by default): the run
  // is solved once with a pose per camera pass, tested, and solved again with the moves found
  // split into before/after identities (with none found, that second solve is the plain one).
  SmootherMoveTestOptions move_test;
  void Validate() const {
    smoother.Validate();
    move_test.Validate();
  }
};

// One start of the solve: where the variables began and where Ceres ended.
struct SmootherStart {
  std::string name;  // "default" (SmootherOptions::initialization), "filter" or "chordal"
  bool usable = false;
  double final_cost = 0.0;  // ½Σ‖r‖², comparable between starts (the same problem)
  int iterations = 0;
  std::string message;  // Ceres' termination message, or why the start failed
};

struct SmoothingRun {
  MappingRun run;  // the smoothed estimate, with the filter pass's dead reckoning
  SmootherSummary summary;
  // The relative-pose measurements fed to the smoother (their detections' corners, in corner
  // mode), time-ordered.
  std::vector<RelativePoseMeasurement> measurements;
  int num_measurements = 0;
  double seconds = 0.0;               // recording + solve + covariances, every start
  std::vector<SmootherStart> starts;  // in the order tried
  std::string chosen_start;           // the one reported in run and summary
  // The joint covariance of every camera pose of run.results.estimate (6n x 6n, in the order
  // of its `cameras`; NetworkSmoother::CamerasCovariance), for consistency checks of the whole
  // map. Empty unless options.joint_camera_covariance, or when the covariances could not be
  // computed (summary.covariance_ok false).
  Eigen::MatrixXd camera_joint_covariance;
  // With options.move_test.enabled: what the test computed (its moves are also
  // run.results.camera_moves, and the moved cameras' later identities are in the estimate).
  std::optional<PassMoveTest> move_test;
  double move_test_seconds = 0.0;  // the per-pass solve and the test (included in seconds)
};

// `prepared` must come from pipeline.Prepare on this dataset. Sets each calibrated camera's
// intrinsics prior (used only with kFreeWithPrior). `filter_estimate`, if given, is a filter's
// answer on the same run (its trajectory, one pose per odometry record, and camera poses):
// with options.alternative_starts the problem is also solved from it and from its chordal
// re-initialization, and the start with the lowest final cost wins. Throws what
// NetworkSmoother throws for invalid options, and std::runtime_error when Ceres rejects every
// start; a solve that Ceres could not finish is reported in summary.usable, with the estimate
// then at its initialization.
SmoothingRun RunSmoothing(const MappingPipeline& pipeline, const Dataset& dataset,
                          const PreparedRun& prepared, const TargetModel& target,
                          const SmoothingOptions& options, const MapEstimate* filter_estimate,
                          const PipelineProgress& progress = {});

// The same problem as RunSmoothing's, solved from `start` alone (a trajectory with a pose per
// odometry record or fewer, and camera poses; e.g. MapEstimateFromTruth in simulation studies,
// whose optimum the other starts are measured against). A start Ceres rejects comes back with
// usable false and the reason in message; invalid options throw as in RunSmoothing.
SmootherStart SolveFromStart(const MappingPipeline& pipeline, const Dataset& dataset,
                             const PreparedRun& prepared, const TargetModel& target,
                             const SmoothingOptions& options, const MapEstimate& start);

// One line per start ("start default: cost 23137.0 after 94 iterations (chosen)"), for the CLI.
std::string DescribeStarts(const SmoothingRun& run);

// The preparation with every detection of a calibrated camera measured, the calibration
// images included (what an offline back-end can use).
PreparedRun WithCalibrationImagesMeasured(const MappingPipeline& pipeline,
                                          const TargetModel& target, PreparedRun prepared);

}  // namespace camnet
