// The pipeline on a small simulated loop (tests/pipeline/small_loop.yaml): every camera is
// calibrated and mapped, the EKF beats dead reckoning by a wide margin, camera errors are within
// a few sigma of the simulator's truth, and what the pipeline records (trajectory at every
// odometry time, one innovation per Observe, dead reckoning = composed odometry) is complete.

#include "camnet/pipeline/mapping_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

#include "camnet/eval/metrics.h"
#include "camnet/pipeline/backend.h"
#include "camnet/target/target_config.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

struct PipelineOutcome {
  PreparedRun prepared;
  MappingRun run;
  Evaluation evaluation;
};

// With true_intrinsics the calibrations are replaced by the simulator's lenses (and zero
// intrinsics covariance) before the measurements are made: the filter alone, without the
// calibration's shared error, which docs/ekf_consistency.md shows the per-measurement C_w
// cannot represent.
const PipelineOutcome& Outcome(std::uint64_t seed, bool true_intrinsics = false) {
  static std::map<std::pair<std::uint64_t, bool>, PipelineOutcome> cache;
  auto it = cache.find({seed, true_intrinsics});
  if (it != cache.end()) return it->second;
  const Dataset& dataset = testing::SmallLoopDataset(seed);
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  PipelineOutcome out;
  out.prepared = pipeline.Prepare(dataset, {}, target);
  if (true_intrinsics) {
    for (const CameraTruth& t : dataset.groundtruth->cameras) {
      out.prepared.calibrations.at(t.cam).result.camera = t.camera;
      out.prepared.calibrations.at(t.cam).result.intrinsics_covariance.setZero();
    }
    pipeline.MeasureDetections(target, &out.prepared);
  }
  std::unique_ptr<Estimator> ekf = MakeEstimator(Backend::kEkf, dataset, BackendOptions{});
  out.run = pipeline.Filter(dataset, out.prepared, *ekf, "ekf");
  out.evaluation = Evaluate(dataset, out.run.results);
  return cache.emplace(std::make_pair(seed, true_intrinsics), std::move(out)).first->second;
}

TEST(MappingPipeline, CalibratesAndMapsEveryCamera) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  const PipelineOutcome& o = Outcome(1);
  ASSERT_EQ(o.prepared.calibrations.size(), 3u);
  for (const auto& [cam, c] : o.prepared.calibrations) {
    EXPECT_TRUE(c.calibrated) << "camera " << cam << ": " << c.message;
    EXPECT_EQ(c.attempts, 1) << "camera " << cam;
    // The calibration used the manoeuvre's images: it finished inside the camera's segment.
    bool inside = false;
    for (const CalibrationSegment& s : dataset.calibration) {
      inside |=
          s.cam == cam && c.t_calibrated_ns >= s.t_begin_ns && c.t_calibrated_ns <= s.t_end_ns;
    }
    EXPECT_TRUE(inside) << "camera " << cam;
  }
  const MapEstimate& map = o.run.results.estimate;
  ASSERT_EQ(map.cameras.size(), 3u);
  EXPECT_TRUE(o.run.statistics.failed_cameras.empty());
  for (const CameraPoseEstimate& c : map.cameras) {
    // Added from the first detection after the calibration finished.
    EXPECT_GE(c.t_added_ns, o.prepared.calibrations.at(c.cam).t_calibrated_ns);
    EXPECT_GT(c.num_accepted, 5) << "camera " << c.cam;
    ASSERT_TRUE(c.intrinsics.has_value());
    EXPECT_EQ(c.intrinsics->num_images, 30);
  }
  EXPECT_TRUE(o.evaluation.estimate.unmapped_cameras.empty());
}

TEST(MappingPipeline, FilterIsFarBetterThanDeadReckoning) {
  const PipelineOutcome& o = Outcome(1);
  ASSERT_TRUE(o.evaluation.dead_reckoning.has_value());
  const MapMetrics& ekf = o.evaluation.estimate;
  const MapMetrics& dr = *o.evaluation.dead_reckoning;
  std::cout << "ekf ATE " << ekf.robot.ate_rmse_m << " m, dead reckoning ATE "
            << dr.robot.ate_rmse_m << " m; camera RMSE " << ekf.camera_position_rmse_m << " m vs "
            << dr.camera_position_rmse_m << " m; 3-sigma area sum "
            << ekf.ellipse_area_3sigma_sum_m2 << " vs " << dr.ellipse_area_3sigma_sum_m2
            << " m^2\n";
  // The cameras are where the filter helps most: dead reckoning places each from one pose of a
  // drifting robot. Between cameras the filter's robot is dead reckoning too, so its ATE gains
  // less.
  EXPECT_LT(ekf.camera_position_rmse_m, 0.5 * dr.camera_position_rmse_m);
  EXPECT_LT(ekf.robot.ate_rmse_m, dr.robot.ate_rmse_m);
  EXPECT_LT(ekf.ellipse_area_3sigma_sum_m2, 0.5 * dr.ellipse_area_3sigma_sum_m2);
  EXPECT_LT(ekf.robot.final_position_error_m, dr.robot.final_position_error_m);
  EXPECT_NEAR(dr.robot.max_jump_m, 0.0, 1e-12);
}

TEST(MappingPipeline, WithTrueIntrinsicsCameraErrorsAreWithinAFewSigma) {
  const PipelineOutcome& o = Outcome(1, true);
  for (const CameraMetrics& c : o.evaluation.estimate.cameras) {
    const CameraPoseEstimate* est = o.run.results.estimate.FindCamera(c.cam);
    ASSERT_NE(est, nullptr);
    std::cout << "camera " << c.cam << ": position error " << c.position_error_m
              << " m, orientation " << c.orientation_error_deg << " deg, NEES " << c.nees << "\n";
    for (int i = 0; i < 6; ++i) {
      EXPECT_LT(std::abs(c.error[i]), 4.0 * std::sqrt(est->covariance(i, i)))
          << "camera " << c.cam << " coordinate " << i;
    }
    // chi-square(6) exceeds 22.5 once in a thousand.
    EXPECT_LT(c.nees, 22.5) << "camera " << c.cam;
  }
  EXPECT_LT(o.evaluation.estimate.robot.final_nees, 16.3);  // chi-square(3), 99.9 %
}

TEST(MappingPipeline, RecordsEveryOdometryTimeEveryObservationAndDeadReckoning) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  const PipelineOutcome& o = Outcome(1);
  std::set<std::int64_t> times;
  for (const OdometryRecord& r : dataset.odometry) times.insert(r.t_ns);
  const MapEstimate& map = o.run.results.estimate;
  ASSERT_EQ(map.trajectory.size(), times.size());
  EXPECT_EQ(map.trajectory.front().t_ns, *times.begin());
  EXPECT_EQ(map.final_robot.t_ns, *times.rbegin());

  const FilterStatistics& s = o.run.statistics;
  EXPECT_EQ(static_cast<int>(o.run.results.innovations.size()), s.num_observations);
  EXPECT_EQ(s.num_accepted + s.num_rejected, s.num_observations);
  // Every measurement is one Observe or one placement, except that a camera placed from its
  // first detection (delayed placement, the default) is also observed at that measurement.
  EXPECT_EQ(s.num_delayed_placements, 3);
  EXPECT_EQ(s.num_observations + s.num_cameras_added - s.num_delayed_placements,
            static_cast<int>(o.prepared.measurements.size()));
  EXPECT_EQ(s.num_dropped_for_gap, 0);
  for (const InnovationRecord& r : o.run.results.innovations) {
    EXPECT_TRUE(std::isfinite(r.chi2));
    EXPECT_NEAR(r.whitened_innovation.squaredNorm(), r.chi2, 1e-6 * (1 + r.chi2));
  }

  // Dead reckoning is the odometry composed from the initial pose, whatever the cameras saw.
  ASSERT_TRUE(o.run.results.dead_reckoning.has_value());
  const std::vector<StampedPose2>& dr = o.run.results.dead_reckoning->trajectory;
  ASSERT_EQ(dr.size(), map.trajectory.size());
  Pose2 pose = dataset.initial_pose;
  std::size_t j = 0;
  for (const OdometryRecord& r : dataset.odometry) {
    pose = Compose(pose, r.increment);
    if (j + 1 < dr.size() && dr[j + 1].t_ns == r.t_ns) ++j;
    if (dr[j].t_ns != r.t_ns) continue;
    EXPECT_NEAR(dr[j].pose.x, pose.x, 1e-9);
    EXPECT_NEAR(dr[j].pose.y, pose.y, 1e-9);
  }
  EXPECT_EQ(o.run.results.dead_reckoning->cameras.size(), 3u);
}

}  // namespace
}  // namespace camnet
