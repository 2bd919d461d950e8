// The offline smoothing pass of a recorded run (camnet/pipeline/smoothing.h).

#include "camnet/pipeline/smoothing.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "camnet/core/worker_threads.h"
#include "camnet/estimation/smoother/pose_graph_initialization.h"
#include "camnet/geometry/pose2.h"
#include "camnet/odometry/odometry_model.h"
#include "camnet/pipeline/network_graph.h"
#include "pipeline/smoothing_internal.h"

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

namespace {

// One recorded smoother with its solve.
struct Candidate {
  std::unique_ptr<NetworkSmoother> smoother;
  MappingRun run;
  SmootherSummary summary;
  SmootherStart start;
  std::exception_ptr error;  // anything but Ceres rejecting the start (rethrown by the caller)
};

// The filter's map re-initialized by the chordal relaxation of the camera-network pose graph
// (rotations first, globally, then translations): independent of where the filter's drift
// put the cameras, so it reaches basins neither the filter nor dead reckoning is in.
MapEstimate ChordalEstimate(const MapEstimate& filter, const Dataset& dataset,
                            const std::vector<RelativePoseMeasurement>& measurements) {
  PoseGraph3d graph = CameraNetworkGraph(filter, dataset.odometry,
                                         OdometryModel(dataset.odometry_noise), measurements);
  InitializeChordal(&graph, G2oInformationConvention::kG2o);
  MapEstimate out;
  out.source = "chordal";
  const int n = static_cast<int>(filter.trajectory.size());
  for (int k = 0; k < n; ++k) {
    out.trajectory.push_back({filter.trajectory[k].t_ns, ProjectToPose2(graph.poses.at(k))});
  }
  for (std::size_t i = 0; i < filter.cameras.size(); ++i) {
    CameraPoseEstimate camera = filter.cameras[i];
    camera.T_world_cam = graph.poses.at(n + static_cast<int>(i));
    out.cameras.push_back(camera);
  }
  return out;
}

// Records the run into a new smoother, started from `initial` if given.
Candidate Record(const MappingPipeline& pipeline, const Dataset& dataset, const PreparedRun& input,
                 const TargetModel& target, const PreparedRun& prepared,
                 const SmootherOptions& options, const MapEstimate* initial,
                 const PipelineProgress& progress) {
  Candidate c;
  c.start.name = initial == nullptr ? "default" : initial->source;
  c.smoother = std::make_unique<NetworkSmoother>(dataset.initial_pose, Mat3::Zero(),
                                                 InitialTimeNs(dataset), &target, options);
  for (const auto& [cam, lens] : input.same_lens) c.smoother->SetSameLens(cam, lens);
  for (const auto& [cam, outcome] : prepared.calibrations) {
    if (outcome.calibrated) {
      c.smoother->SetIntrinsicsPrior(cam, outcome.result.intrinsics_covariance);
    }
  }
  c.run = pipeline.Filter(dataset, input, *c.smoother, "smoother", progress);
  if (initial != nullptr) {
    std::map<int, Pose3> cameras;
    for (const CameraPoseEstimate& camera : initial->cameras) {
      if (c.smoother->HasCamera(camera.cam)) cameras[camera.cam] = camera.T_world_cam;
    }
    c.smoother->SetInitialEstimate(initial->trajectory, cameras);
  }
  return c;
}

void Solve(Candidate* c) {
  try {
    c->summary = c->smoother->Solve();
    c->start.usable = c->summary.usable;
    c->start.final_cost = c->summary.final_cost;
    c->start.iterations = c->summary.iterations;
    c->start.message = c->summary.message;
  } catch (const std::runtime_error& e) {  // Ceres rejected the problem at this start
    c->start.message = e.what();
    c->smoother.reset();
  } catch (...) {
    c->error = std::current_exception();
  }
}

SmootherOptions ForDataset(const SmoothingOptions& options, const Dataset& dataset) {
  options.Validate();
  SmootherOptions smoother_options = options.smoother;
  if (dataset.pixel_sigma > 0.0) smoother_options.pixel_sigma_px = dataset.pixel_sigma;
  return smoother_options;
}

}  // namespace

PreparedRun pipeline_internal::SmootherInput(const MappingPipeline& pipeline,
                                             const TargetModel& target, const PreparedRun& prepared,
                                             const SmoothingOptions& options) {
  return options.use_calibration_images ? WithCalibrationImagesMeasured(pipeline, target, prepared)
                                        : prepared;
}

using pipeline_internal::SmootherInput;

SmootherStart SolveFromStart(const MappingPipeline& pipeline, const Dataset& dataset,
                             const PreparedRun& prepared, const TargetModel& target,
                             const SmoothingOptions& options, const MapEstimate& start) {
  const SmootherOptions smoother_options = ForDataset(options, dataset);
  const PreparedRun input = SmootherInput(pipeline, target, prepared, options);
  Candidate c = Record(pipeline, dataset, input, target, prepared, smoother_options, &start, {});
  Solve(&c);
  if (c.error) std::rethrow_exception(c.error);
  return c.start;
}

SmoothingRun pipeline_internal::RunSmoothingOnce(
    const MappingPipeline& pipeline, const Dataset& dataset, const PreparedRun& prepared,
    const TargetModel& target, const SmoothingOptions& options, const MapEstimate* filter_estimate,
    const PipelineProgress& progress, const MapEstimate* only_start) {
  const auto start = std::chrono::steady_clock::now();
  const SmootherOptions smoother_options = ForDataset(options, dataset);
  const PreparedRun input = SmootherInput(pipeline, target, prepared, options);

  std::vector<Candidate> candidates;
  candidates.push_back(
      Record(pipeline, dataset, input, target, prepared, smoother_options, only_start, progress));
  MapEstimate filter_start, chordal_start;
  if (options.alternative_starts && filter_estimate != nullptr && only_start == nullptr) {
    filter_start = *filter_estimate;
    filter_start.source = "filter";
    candidates.push_back(
        Record(pipeline, dataset, input, target, prepared, smoother_options, &filter_start, {}));
    try {
      chordal_start = ChordalEstimate(*filter_estimate, dataset, input.measurements);
      candidates.push_back(
          Record(pipeline, dataset, input, target, prepared, smoother_options, &chordal_start, {}));
    } catch (const std::invalid_argument& e) {  // e.g. a camera the graph cannot reach
      Candidate failed;
      failed.start.name = "chordal";
      failed.start.message = e.what();
      candidates.push_back(std::move(failed));
    }
  }
  // The starts are independent problems: solve them side by side.
  std::vector<std::thread> others;
  {
    JoinOnExit join(&others);  // a start that fails waits for the running solves, then throws
    for (std::size_t i = 1; i < candidates.size(); ++i) {
      if (!candidates[i].smoother) continue;
      try {
        others.emplace_back(Solve, &candidates[i]);
      } catch (const std::system_error& e) {
        throw std::runtime_error(std::string("smoother: cannot start the thread of the '") +
                                 candidates[i].start.name + "' start: " + e.what());
      }
    }
    Solve(&candidates.front());
  }
  for (const Candidate& c : candidates) {
    if (c.error) std::rethrow_exception(c.error);
  }
  // The lowest cost among usable solves; else the first that ran at all.
  Candidate* best = nullptr;
  for (Candidate& c : candidates) {
    if (!c.smoother) continue;
    const bool better =
        best == nullptr || (c.start.usable && !best->start.usable) ||
        (c.start.usable == best->start.usable && c.start.final_cost < best->start.final_cost);
    if (better) best = &c;
  }
  if (best == nullptr) {
    throw std::runtime_error(candidates.front().start.message);
  }

  SmoothingRun out;
  for (const Candidate& c : candidates) out.starts.push_back(c.start);
  out.chosen_start = best->start.name;
  out.measurements = input.measurements;
  out.num_measurements = static_cast<int>(out.measurements.size());
  out.run = std::move(best->run);
  out.summary = best->summary;
  ReplaceWithSmoothed(*best->smoother, &out.run.results.estimate);
  if (options.joint_camera_covariance && out.summary.covariance_ok) {
    std::vector<int> cams;
    for (const CameraPoseEstimate& camera : out.run.results.estimate.cameras) {
      cams.push_back(camera.cam);
    }
    out.camera_joint_covariance = best->smoother->CamerasCovariance(cams);
  }
  out.run.results.innovations.clear();  // the smoother gates nothing: no innovations to log
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

SmoothingRun RunSmoothing(const MappingPipeline& pipeline, const Dataset& dataset,
                          const PreparedRun& prepared, const TargetModel& target,
                          const SmoothingOptions& options, const MapEstimate* filter_estimate,
                          const PipelineProgress& progress) {
  if (options.move_test.enabled) {
    return pipeline_internal::RunSmoothingWithMoveTest(pipeline, dataset, prepared, target, options,
                                                       filter_estimate, progress);
  }
  return pipeline_internal::RunSmoothingOnce(pipeline, dataset, prepared, target, options,
                                             filter_estimate, progress);
}

std::string DescribeStarts(const SmoothingRun& run) {
  std::ostringstream out;
  for (const SmootherStart& start : run.starts) {
    out << "start " << start.name << ": ";
    if (start.iterations > 0 || start.usable) {
      out << "cost " << std::fixed << std::setprecision(1) << start.final_cost << " after "
          << start.iterations << " iterations";
      if (!start.usable) out << " (unusable: " << start.message << ")";
    } else {
      out << "failed: " << start.message;
    }
    if (start.name == run.chosen_start) out << " (chosen)";
    out << "\n";
  }
  return out.str();
}

}  // namespace camnet
