#pragma once
// Stage 2 of the mapping pipeline as an incremental loop (camnet/pipeline/mapping_pipeline.h):
// odometry records and measurements, in time order, into one Estimator, with the rules every
// caller shares: a measurement is fused right after the latest odometry record at or before its
// time and dropped when it is more than max_detection_odometry_gap_ns after it (or before the
// first record); a camera's first measurement places it (AddCamera), or, when the robot pose of
// its first sighting was held, the held pose places it from its delayed-placement measurement
// and this one updates the robot; a camera the estimator refuses stays out. The robot pose is
// recorded at every odometry time after the measurements of that time, every Observe's result
// is logged, and (optionally) an odometry-only EKF runs alongside with the same placements.
//
// A camera found moved (CameraMoveMonitor, MappingPipelineOptions::move_window) continues as a
// new identity, id + kMovedCameraIdStride: its next detection places that one afresh.
//
// The batch Filter replays a preparation through it; the online session feeds it live.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/estimator.h"
#include "camnet/odometry/odometry_model.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "pipeline/camera_move_monitor.h"

namespace camnet::pipeline_internal {

class EstimatorFeed {
 public:
  // `estimator` must start empty at (initial_pose, t0_ns) and outlive the feed; `source` names
  // it in the results. `dead_reckoning` adds the odometry-only estimate.
  EstimatorFeed(Estimator& estimator, std::string source, const Pose2& initial_pose,
                std::int64_t t0_ns, const OdometryModel& odometry_model,
                const MappingPipelineOptions& options, bool dead_reckoning);

  // One odometry record (Propagate with its increment covariance).
  void Propagate(const OdometryRecord& record);

  // The robot pose at the sighting of camera `cam` at t_ns, for its delayed placement (the
  // estimator and the dead reckoning hold it when they can). Ignored before the first record
  // or past the gap.
  void Hold(int cam, std::int64_t t_ns);
  // Drops a hold that will not be used.
  void Release(int cam);
  bool Holds(int cam) const { return held_.count(cam) != 0; }

  // One measurement. `intrinsics` is the camera's calibration (AddCamera hands it on);
  // `placement` its delayed-placement measurement when the caller has one (used when the pose
  // is held).
  void Measure(const Observation& observation, const CameraModel* intrinsics,
               const Observation* placement);

  Estimator& estimator() { return *estimator_; }
  const Estimator& estimator() const { return *estimator_; }
  const FilterStatistics& statistics() const { return run_.statistics; }
  // When each mapped camera was placed (time of the measurement that placed it).
  const std::map<int, std::int64_t>& PlacementTimes() const { return t_added_; }
  const std::vector<InnovationRecord>& Innovations() const { return run_.results.innovations; }
  // The cameras found moved so far, in the order found.
  const std::vector<CameraMoveReport>& CameraMoves() const { return run_.results.camera_moves; }

  // The run as MappingPipeline::Filter returns it: the estimate (trajectory with the latest
  // record's pose, cameras with the intrinsics of `calibrations`), the dead reckoning, the
  // innovations and the statistics (seconds: time spent inside the feed).
  MappingRun Result(const std::string& dataset_name,
                    const std::map<int, CameraCalibrationOutcome>& calibrations) const;

 private:
  Estimator* estimator_;
  std::string source_;
  OdometryModel odometry_model_;
  MappingPipelineOptions options_;
  std::unique_ptr<Ekf> dead_reckoning_;
  MappingRun run_;  // statistics and innovations as they accumulate
  std::vector<StampedPose2> trajectory_;
  std::vector<StampedPose2> dr_trajectory_;
  std::map<int, std::int64_t> t_added_;
  std::map<int, std::int64_t> dr_t_added_;
  std::set<int> held_;
  CameraMoveMonitor move_monitor_;
  std::map<int, int> identity_;  // camera id in the detections -> its identity after moves
  std::map<int, int> original_;  // identity after a move -> camera id in the detections
  std::optional<std::int64_t> t_record_ns_;  // the latest odometry record's time
  double seconds_ = 0.0;
};

}  // namespace camnet::pipeline_internal
