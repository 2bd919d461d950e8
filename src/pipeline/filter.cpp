// Stage 2 of the mapping pipeline: odometry and measurements in time order through a back-end,
// with dead reckoning alongside (camnet/pipeline/mapping_pipeline.h).

#include <algorithm>
#include <chrono>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/odometry/odometry_model.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/target/target_config.h"

namespace camnet {
namespace {

// Appends (t_ns, pose), replacing the last entry when two odometry records share a time.
void Record(std::vector<StampedPose2>* trajectory, std::int64_t t_ns, const Pose2& pose) {
  if (!trajectory->empty() && trajectory->back().t_ns == t_ns) {
    trajectory->back().pose = pose;
  } else {
    trajectory->push_back({t_ns, pose});
  }
}

CameraCalibrationFile IntrinsicsFile(const CameraCalibrationOutcome& outcome) {
  CameraCalibrationFile file;
  file.camera = outcome.result.camera;
  file.param_std = outcome.result.param_std;
  file.rms_px = outcome.result.rms_px;
  file.num_images = static_cast<int>(outcome.result.images.size());
  file.camera_name = "cam" + std::to_string(outcome.cam);
  return file;
}

MapEstimate ReadOut(const Estimator& estimator, const std::string& source,
                    std::vector<StampedPose2> trajectory,
                    const std::map<int, std::int64_t>& t_added,
                    const std::vector<InnovationRecord>& innovations, const PreparedRun& prepared) {
  MapEstimate map;
  map.source = source;
  map.trajectory = std::move(trajectory);
  map.final_robot.t_ns = map.trajectory.back().t_ns;
  map.final_robot.pose = estimator.RobotPose();
  map.final_robot.covariance = estimator.RobotCovariance();
  std::vector<int> cams = estimator.Cameras();
  std::sort(cams.begin(), cams.end());
  for (int cam : cams) {
    CameraPoseEstimate c;
    c.cam = cam;
    c.t_added_ns = t_added.at(cam);
    c.T_world_cam = estimator.CameraPose(cam);
    c.covariance = estimator.CameraCovariance(cam);
    for (const InnovationRecord& r : innovations) {
      if (r.cam != cam) continue;
      (r.accepted ? c.num_accepted : c.num_rejected)++;
    }
    c.intrinsics = IntrinsicsFile(prepared.calibrations.at(cam));
    map.cameras.push_back(c);
  }
  return map;
}

InnovationRecord ToRecord(const ObservationResult& r) {
  InnovationRecord rec;
  rec.cam = r.cam;
  rec.t_ns = r.t_ns;
  rec.accepted = r.accepted;
  rec.chi2 = r.chi2;
  rec.innovation = r.innovation;
  rec.whitened_innovation = r.whitened_innovation;
  return rec;
}

}  // namespace

std::int64_t InitialTimeNs(const Dataset& dataset) {
  if (dataset.odometry.empty()) {
    throw std::invalid_argument("dataset '" + dataset.name + "' has no odometry");
  }
  return dataset.odometry.front().t_ns;
}

MappingRun MappingPipeline::Filter(const Dataset& dataset, const PreparedRun& prepared,
                                   Estimator& estimator, const std::string& source,
                                   const PipelineProgress& progress) const {
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t t0 = InitialTimeNs(dataset);
  if (estimator.TimeNs() != t0 || !estimator.Cameras().empty()) {
    throw std::invalid_argument("MappingPipeline::Filter: the " + source +
                                " estimator must start empty at the dataset's first odometry "
                                "time " +
                                std::to_string(t0) + " ns");
  }
  if (prepared.measurements.size() != prepared.measurement_detection.size() ||
      prepared.measurements.size() != prepared.measurement_shared_covariance.size()) {
    throw std::invalid_argument("MappingPipeline::Filter: inconsistent preparation");
  }
  const OdometryModel odometry_model(dataset.odometry_noise);
  // Dead reckoning: the paper's filter without updates, so camera placements and their
  // covariances come out of the same augmentation as the estimate's.
  Ekf dead_reckoning(dataset.initial_pose, Mat3::Zero(), t0);

  MappingRun run;
  FilterStatistics& stats = run.statistics;
  std::vector<StampedPose2> trajectory;
  std::vector<StampedPose2> dr_trajectory;
  std::map<int, std::int64_t> t_added;
  std::map<int, std::int64_t> dr_t_added;
  std::vector<InnovationRecord>& innovations = run.results.innovations;

  // Cameras whose robot pose at their first detection the estimator holds (delayed
  // placement); the dead reckoning holds the same ones, so both place cameras alike.
  std::set<int> held;
  std::vector<std::pair<std::int64_t, int>> placement_times;
  for (const auto& [cam, placement] : prepared.delayed_placements) {
    placement_times.emplace_back(placement.measurement.t_ns, cam);
  }
  std::sort(placement_times.begin(), placement_times.end());
  std::size_t next_placement = 0;

  const auto& z_all = prepared.measurements;
  std::size_t next = 0;
  // Detections before the first odometry record have no pose to be fused with.
  while (next < z_all.size() && z_all[next].t_ns < t0) {
    ++stats.num_dropped_for_gap;
    ++next;
  }
  const std::size_t num_records = dataset.odometry.size();
  for (std::size_t k = 0; k < num_records; ++k) {
    const OdometryRecord& record = dataset.odometry[k];
    const Mat3 Q = odometry_model.IncrementCovariance(record.increment);
    estimator.Propagate(record.t_ns, record.increment, Q);
    dead_reckoning.Propagate(record.t_ns, record.increment, Q);
    ++stats.num_odometry;

    const std::int64_t t_next = k + 1 < num_records ? dataset.odometry[k + 1].t_ns
                                                    : std::numeric_limits<std::int64_t>::max();
    for (;
         next_placement < placement_times.size() && placement_times[next_placement].first < t_next;
         ++next_placement) {
      const auto [t_first, cam] = placement_times[next_placement];
      if (t_first < record.t_ns || t_first - record.t_ns > options_.max_detection_odometry_gap_ns) {
        continue;
      }
      if (estimator.HoldRobotPose(cam)) {
        held.insert(cam);
        dead_reckoning.HoldRobotPose(cam);
      }
    }
    for (; next < z_all.size() && z_all[next].t_ns < t_next; ++next) {
      const RelativePoseMeasurement& z = z_all[next];
      const std::int64_t gap = z.t_ns - record.t_ns;
      if (gap > options_.max_detection_odometry_gap_ns) {
        ++stats.num_dropped_for_gap;
        continue;
      }
      stats.max_detection_gap_ns = std::max(stats.max_detection_gap_ns, gap);
      if (stats.failed_cameras.count(z.cam) != 0) continue;
      const Observation observation{z, &prepared.detections[prepared.measurement_detection[next]],
                                    prepared.measurement_shared_covariance[next]};
      if (!estimator.HasCamera(z.cam)) {
        const CameraModel& intrinsics = prepared.calibrations.at(z.cam).result.camera;
        // With a held pose the camera is placed from its first detection and this one updates
        // the robot; otherwise this one places it.
        const bool delayed = held.erase(z.cam) != 0;
        const Observation placement =
            delayed
                ? Observation{prepared.delayed_placements.at(z.cam).measurement,
                              &prepared.detections[prepared.delayed_placements.at(z.cam).detection],
                              prepared.delayed_placements.at(z.cam).shared_covariance}
                : observation;
        try {
          estimator.AddCamera(placement, &intrinsics);
        } catch (const std::exception& e) {
          stats.failed_cameras[z.cam] = e.what();
          estimator.ReleaseRobotPose(z.cam);
          dead_reckoning.ReleaseRobotPose(z.cam);
          continue;
        }
        t_added[z.cam] = z.t_ns;
        ++stats.num_cameras_added;
        if (delayed) ++stats.num_delayed_placements;
        try {
          dead_reckoning.AugmentCamera(placement.measurement, placement.shared_covariance);
          dr_t_added[z.cam] = z.t_ns;
        } catch (const std::exception&) {
          // The odometry-only pose may put a nearly vertical camera past the limit the
          // estimate's did not reach; it then stays out of the dead-reckoning map only.
          dead_reckoning.ReleaseRobotPose(z.cam);
        }
        if (!delayed) continue;
      }
      const ObservationResult result = estimator.Observe(observation);
      ++stats.num_observations;
      (result.accepted ? stats.num_accepted : stats.num_rejected)++;
      innovations.push_back(ToRecord(result));
    }
    Record(&trajectory, record.t_ns, estimator.RobotPose());
    Record(&dr_trajectory, record.t_ns, dead_reckoning.RobotPose());
    if (progress && (k + 1 == num_records || k % 1024 == 0)) progress("filter", k + 1, num_records);
  }

  run.results.dataset_name = dataset.name;
  run.results.estimate =
      ReadOut(estimator, source, std::move(trajectory), t_added, innovations, prepared);
  run.results.dead_reckoning =
      ReadOut(dead_reckoning, "dead_reckoning", std::move(dr_trajectory), dr_t_added, {}, prepared);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

MappingRun MappingPipeline::Run(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                                Estimator& estimator, const std::string& source,
                                const PipelineProgress& progress) const {
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun prepared = Prepare(dataset, dataset_dir, target, progress);
  return Filter(dataset, prepared, estimator, source, progress);
}

MappingPipeline::MappingPipeline(MappingPipelineOptions options) : options_(std::move(options)) {
  options_.Validate();
}

}  // namespace camnet
