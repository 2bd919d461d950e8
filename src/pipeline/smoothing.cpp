// The offline smoothing pass of a recorded run (camnet/pipeline/smoothing.h).

#include "camnet/pipeline/smoothing.h"

#include <chrono>
#include <limits>
#include <map>

namespace camnet {
namespace {

// The smoother's answer in the pipeline's result layout: the filter pass recorded the times,
// the cameras and the (empty) innovations; the poses and covariances come from the solve.
void ReplaceWithSmoothed(const NetworkSmoother& smoother, MapEstimate* estimate) {
  std::map<std::int64_t, Pose2> smoothed;
  for (const StampedPose2& pose : smoother.Trajectory()) smoothed[pose.t_ns] = pose.pose;
  for (StampedPose2& pose : estimate->trajectory) pose.pose = smoothed.at(pose.t_ns);
  estimate->final_robot.pose = estimate->trajectory.back().pose;
  estimate->final_robot.covariance = smoother.RobotCovariance();
  for (CameraPoseEstimate& camera : estimate->cameras) {
    camera.T_world_cam = smoother.CameraPose(camera.cam);
    camera.covariance = smoother.CameraCovariance(camera.cam);
    if (camera.intrinsics) {
      camera.intrinsics->camera = smoother.Intrinsics(camera.cam);
      const IntrinsicsCovariance K = smoother.IntrinsicsCovarianceOf(camera.cam);
      if (!K.isZero(0.0)) camera.intrinsics->param_std = K.diagonal().cwiseSqrt();
    }
  }
}

}  // namespace

SmootherOptions OfflineSmootherOptions() {
  SmootherOptions options;
  options.measurements = SmootherMeasurements::kCorners;
  options.robot_poses = SmootherRobotPoses::kEveryStep;
  options.intrinsics = SmootherIntrinsics::kFree;
  return options;
}

PreparedRun WithCalibrationImagesMeasured(const MappingPipeline& pipeline,
                                          const TargetModel& target, PreparedRun prepared) {
  // MeasureDetections measures what comes after each camera's calibration-finish time; moving
  // that time before the run makes it measure every detection of a calibrated camera.
  std::map<int, std::int64_t> finish;
  for (auto& [cam, outcome] : prepared.calibrations) {
    finish[cam] = outcome.t_calibrated_ns;
    if (outcome.calibrated) outcome.t_calibrated_ns = std::numeric_limits<std::int64_t>::min();
  }
  pipeline.MeasureDetections(target, &prepared);
  for (auto& [cam, outcome] : prepared.calibrations) outcome.t_calibrated_ns = finish.at(cam);
  return prepared;
}

SmoothingRun RunSmoothing(const MappingPipeline& pipeline, const Dataset& dataset,
                          const PreparedRun& prepared, const TargetModel& target,
                          const SmoothingOptions& options, const PipelineProgress& progress) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  SmootherOptions smoother_options = options.smoother;
  if (dataset.pixel_sigma > 0.0) smoother_options.pixel_sigma_px = dataset.pixel_sigma;
  NetworkSmoother smoother(dataset.initial_pose, Mat3::Zero(), InitialTimeNs(dataset), &target,
                           smoother_options);
  for (const auto& [cam, outcome] : prepared.calibrations) {
    if (outcome.calibrated) smoother.SetIntrinsicsPrior(cam, outcome.result.intrinsics_covariance);
  }
  SmoothingRun out;
  if (options.use_calibration_images) {
    const PreparedRun all = WithCalibrationImagesMeasured(pipeline, target, prepared);
    out.measurements = all.measurements;
    out.run = pipeline.Filter(dataset, all, smoother, "smoother", progress);
  } else {
    out.measurements = prepared.measurements;
    out.run = pipeline.Filter(dataset, prepared, smoother, "smoother", progress);
  }
  out.num_measurements = static_cast<int>(out.measurements.size());
  out.summary = smoother.Solve();
  ReplaceWithSmoothed(smoother, &out.run.results.estimate);
  out.run.results.innovations.clear();  // the smoother gates nothing: no innovations to log
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace camnet
