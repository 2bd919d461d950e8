#include "pipeline/estimator_feed.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include "camnet/io/dataset_layout.h"

namespace camnet::pipeline_internal {
namespace {

// Adds the time from construction to destruction to *seconds.
class Stopwatch {
 public:
  explicit Stopwatch(double* seconds)
      : seconds_(seconds), start_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() {
    *seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double* seconds_;
  std::chrono::steady_clock::time_point start_;
};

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
  file.camera_name = CameraFolderName(outcome.cam);
  return file;
}

MapEstimate ReadOut(const Estimator& estimator, const std::string& source,
                    std::vector<StampedPose2> trajectory,
                    const std::map<int, std::int64_t>& t_added,
                    const std::vector<InnovationRecord>& innovations,
                    const std::map<int, CameraCalibrationOutcome>& calibrations,
                    const std::map<int, int>& original) {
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
    // A moved camera's new identity has the same lens.
    const auto it = original.find(cam);
    c.intrinsics = IntrinsicsFile(calibrations.at(it == original.end() ? cam : it->second));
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

EstimatorFeed::EstimatorFeed(Estimator& estimator, std::string source, const Pose2& initial_pose,
                             std::int64_t t0_ns, const OdometryModel& odometry_model,
                             const MappingPipelineOptions& options, bool dead_reckoning)
    : estimator_(&estimator),
      source_(std::move(source)),
      odometry_model_(odometry_model),
      options_(options),
      move_monitor_(options.move_window, options.move_min_gated) {
  if (estimator.TimeNs() != t0_ns || !estimator.Cameras().empty()) {
    throw std::invalid_argument("mapping pipeline: the " + source_ +
                                " estimator must start empty at the run's first odometry time " +
                                std::to_string(t0_ns) + " ns");
  }
  // Dead reckoning: the paper's filter without updates, so camera placements and their
  // covariances come out of the same augmentation as the estimate's.
  if (dead_reckoning) dead_reckoning_ = std::make_unique<Ekf>(initial_pose, Mat3::Zero(), t0_ns);
}

void EstimatorFeed::Propagate(const OdometryRecord& record) {
  Stopwatch watch(&seconds_);
  if (t_record_ns_) {
    Record(&trajectory_, *t_record_ns_, estimator_->RobotPose());
    if (dead_reckoning_) Record(&dr_trajectory_, *t_record_ns_, dead_reckoning_->RobotPose());
  }
  const Mat3 Q = odometry_model_.IncrementCovariance(record.increment);
  estimator_->Propagate(record.t_ns, record.increment, Q);
  if (dead_reckoning_) dead_reckoning_->Propagate(record.t_ns, record.increment, Q);
  ++run_.statistics.num_odometry;
  t_record_ns_ = record.t_ns;
}

void EstimatorFeed::Hold(int cam, std::int64_t t_ns) {
  Stopwatch watch(&seconds_);
  if (!t_record_ns_ || t_ns < *t_record_ns_ ||
      t_ns - *t_record_ns_ > options_.max_detection_odometry_gap_ns) {
    return;
  }
  if (estimator_->HoldRobotPose(cam)) {
    held_.insert(cam);
    if (dead_reckoning_) dead_reckoning_->HoldRobotPose(cam);
  }
}

void EstimatorFeed::Release(int cam) {
  if (held_.erase(cam) == 0) return;
  estimator_->ReleaseRobotPose(cam);
  if (dead_reckoning_) dead_reckoning_->ReleaseRobotPose(cam);
}

void EstimatorFeed::Measure(const Observation& detected, const CameraModel* intrinsics,
                            const Observation* placement) {
  Stopwatch watch(&seconds_);
  FilterStatistics& stats = run_.statistics;
  // After a move the detections of the camera are its new identity's.
  Observation observation = detected;
  if (const auto it = identity_.find(detected.measurement.cam); it != identity_.end()) {
    observation.measurement.cam = it->second;
    // The shared part is taken relative to the old identity's placement measurement, which
    // the new one does not have: it stays in the measurement's covariance, as independent noise.
    observation.shared_covariance.setZero();
  }
  const RelativePoseMeasurement& z = observation.measurement;
  // Detections before the first odometry record have no pose to be fused with.
  if (!t_record_ns_ || z.t_ns < *t_record_ns_) {
    ++stats.num_dropped_for_gap;
    return;
  }
  const std::int64_t gap = z.t_ns - *t_record_ns_;
  if (gap > options_.max_detection_odometry_gap_ns) {
    ++stats.num_dropped_for_gap;
    return;
  }
  stats.max_detection_gap_ns = std::max(stats.max_detection_gap_ns, gap);
  if (stats.failed_cameras.count(z.cam) != 0) return;
  if (!estimator_->HasCamera(z.cam)) {
    // With a held pose the camera is placed from its first sighting and this one updates the
    // robot; otherwise this one places it.
    const bool delayed = held_.erase(z.cam) != 0;
    if (delayed && placement == nullptr) {
      throw std::invalid_argument("mapping pipeline: camera " + std::to_string(z.cam) +
                                  "'s robot pose is held but no placement measurement came");
    }
    const Observation& placed_by = delayed ? *placement : observation;
    try {
      estimator_->AddCamera(placed_by, intrinsics);
    } catch (const std::exception& e) {
      stats.failed_cameras[z.cam] = e.what();
      estimator_->ReleaseRobotPose(z.cam);
      if (dead_reckoning_) dead_reckoning_->ReleaseRobotPose(z.cam);
      return;
    }
    t_added_[z.cam] = z.t_ns;
    ++stats.num_cameras_added;
    if (delayed) ++stats.num_delayed_placements;
    if (dead_reckoning_) {
      try {
        dead_reckoning_->AugmentCamera(placed_by.measurement, placed_by.shared_covariance);
        dr_t_added_[z.cam] = z.t_ns;
      } catch (const std::exception&) {
        // The odometry-only pose may put a nearly vertical camera past the limit the
        // estimate's did not reach; it then stays out of the dead-reckoning map only (its
        // absence there is what reports it).
        dead_reckoning_->ReleaseRobotPose(z.cam);
      }
    }
    if (!delayed) return;
  }
  const ObservationResult result = estimator_->Observe(observation);
  ++stats.num_observations;
  (result.accepted ? stats.num_accepted : stats.num_rejected)++;
  run_.results.innovations.push_back(ToRecord(result));
  if (std::optional<CameraMoveReport> move =
          move_monitor_.Add(z.cam, z.t_ns, result.accepted, result.chi2)) {
    const int detected_as = detected.measurement.cam;
    move->new_cam = z.cam + kMovedCameraIdStride;
    identity_[detected_as] = move->new_cam;
    original_[move->new_cam] = detected_as;
    run_.results.camera_moves.push_back(*move);
    ++stats.num_camera_moves;
  }
}

MappingRun EstimatorFeed::Result(
    const std::string& dataset_name,
    const std::map<int, CameraCalibrationOutcome>& calibrations) const {
  if (!t_record_ns_) {
    throw std::invalid_argument("mapping pipeline: run '" + dataset_name + "' has no odometry");
  }
  MappingRun run = run_;
  std::vector<StampedPose2> trajectory = trajectory_;
  Record(&trajectory, *t_record_ns_, estimator_->RobotPose());
  run.results.dataset_name = dataset_name;
  run.results.estimate = ReadOut(*estimator_, source_, std::move(trajectory), t_added_,
                                 run.results.innovations, calibrations, original_);
  if (dead_reckoning_) {
    std::vector<StampedPose2> dr = dr_trajectory_;
    Record(&dr, *t_record_ns_, dead_reckoning_->RobotPose());
    run.results.dead_reckoning = ReadOut(*dead_reckoning_, "dead_reckoning", std::move(dr),
                                         dr_t_added_, {}, calibrations, original_);
  }
  run.statistics.seconds = seconds_;
  return run;
}

}  // namespace camnet::pipeline_internal
