// The offline smoothing pass (camnet/pipeline/smoothing.h) on the small simulated loop, checked
// against the simulator's truth and against the EKF on the same preparation: the smoother uses
// the calibration images too, its trajectory is far better than odometry and has no filter-style
// jumps, its camera errors are within its own covariance, and the joint refinement improves on the
// per-camera calibrations' intrinsics. Plus the `smoother:` section of a mapping config.

#include "camnet/pipeline/smoothing.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "camnet/eval/metrics.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/target/target_config.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

struct Both {
  PreparedRun prepared;
  MappingRun ekf;
  SmoothingRun smoothed;
  MapMetrics ekf_metrics, smoother_metrics;
};

const Both& RunBoth(std::uint64_t seed) {
  static std::map<std::uint64_t, Both> cache;
  auto it = cache.find(seed);
  if (it != cache.end()) return it->second;
  const Dataset& dataset = testing::SmallLoopDataset(seed);
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  Both b;
  b.prepared = pipeline.Prepare(dataset, {}, target);
  std::unique_ptr<Estimator> ekf = MakeEstimator(Backend::kEkf, dataset, BackendOptions{});
  b.ekf = pipeline.Filter(dataset, b.prepared, *ekf, "ekf");
  b.smoothed = RunSmoothing(pipeline, dataset, b.prepared, target, SmoothingOptions{}, nullptr);
  b.ekf_metrics =
      ComputeMapMetrics(*dataset.groundtruth, b.ekf.results.estimate, &dataset.odometry);
  b.smoother_metrics =
      ComputeMapMetrics(*dataset.groundtruth, b.smoothed.run.results.estimate, &dataset.odometry);
  return cache.emplace(seed, std::move(b)).first->second;
}

TEST(Smoothing, UsesTheCalibrationImagesAsMeasurements) {
  const Both& b = RunBoth(1);
  ASSERT_TRUE(b.smoothed.summary.usable) << b.smoothed.summary.message;
  ASSERT_TRUE(b.smoothed.summary.covariance_ok) << b.smoothed.summary.message;
  // Every detection of a calibrated camera: the ones after calibration plus the ones before.
  EXPECT_EQ(b.smoothed.num_measurements,
            static_cast<int>(b.prepared.measurements.size()) + b.prepared.num_before_calibration);
  EXPECT_EQ(b.smoothed.summary.num_cameras, 3);
  // Each camera enters the map at its first calibration image, not after its calibration.
  for (const CameraPoseEstimate& c : b.smoothed.run.results.estimate.cameras) {
    EXPECT_LT(c.t_added_ns, b.prepared.calibrations.at(c.cam).t_calibrated_ns) << "cam " << c.cam;
  }
}

TEST(Smoothing, FarBetterThanOdometryAndWithoutJumps) {
  // On this loop the EKF stays linear (a tenth of the default heading noise) and, with its
  // delayed camera placement, is about as accurate as the smoother (8 seeds: ATE 0.16 vs
  // 0.14 m, cameras 0.17 vs 0.17 m), so neither wins on every seed; docs/filter_vs_smoother.md
  // compares them over 20 office seeds, where the filter is not linear. What holds on every
  // seed: the smoother is far better than odometry alone, and its trajectory has none of the
  // filter's one-step corrections.
  for (std::uint64_t seed : {1, 2}) {
    const Both& b = RunBoth(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const MapMetrics odometry = ComputeMapMetrics(*testing::SmallLoopDataset(seed).groundtruth,
                                                  *b.ekf.results.dead_reckoning, nullptr);
    EXPECT_LT(b.smoother_metrics.robot.ate_rmse_m, 0.7 * odometry.robot.ate_rmse_m);
    // The smoother's trajectory follows the odometry everywhere, to within its noise per
    // 10 cm step.
    EXPECT_LT(b.smoother_metrics.robot.max_jump_m, 0.05);
    EXPECT_LT(b.smoother_metrics.robot.max_jump_m, 0.2 * b.ekf_metrics.robot.max_jump_m);
  }
}

TEST(Smoothing, CameraErrorsAreWithinTheirCovariance) {
  // Pooled over two seeds and three cameras: 6 samples of a 6-dof NEES. The 99.9 % bound of
  // their mean (chi2_36(0.999) / 6 = 11.2) fails an overconfident smoother.
  double sum = 0.0;
  int n = 0;
  for (std::uint64_t seed : {1, 2}) {
    for (const CameraMetrics& c : RunBoth(seed).smoother_metrics.cameras) {
      ASSERT_TRUE(std::isfinite(c.nees)) << "cam " << c.cam;
      sum += c.nees;
      ++n;
    }
  }
  ASSERT_EQ(n, 6);
  EXPECT_LT(sum / n, 11.2);
  EXPECT_GT(sum / n, 1.0);  // nor grossly pessimistic
}

TEST(Smoothing, JointRefinementImprovesOnTheCalibrations) {
  double calibrated = 0.0, refined = 0.0;
  for (std::uint64_t seed : {1, 2}) {
    const Dataset& dataset = testing::SmallLoopDataset(seed);
    const Both& b = RunBoth(seed);
    for (const CameraTruth& t : dataset.groundtruth->cameras) {
      const CameraPoseEstimate* c = b.smoothed.run.results.estimate.FindCamera(t.cam);
      ASSERT_NE(c, nullptr);
      ASSERT_TRUE(c->intrinsics.has_value());
      calibrated += (b.prepared.calibrations.at(t.cam).result.camera.params - t.camera.params)
                        .head<4>()
                        .squaredNorm();
      refined += (c->intrinsics->camera.params - t.camera.params).head<4>().squaredNorm();
    }
  }
  EXPECT_LT(refined, 0.5 * calibrated) << "fx fy cx cy squared error sums: refined " << refined
                                       << " px^2, per-camera calibration " << calibrated;
}

TEST(Smoothing, FilterOnlyDataIsAnOption) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  const Both& b = RunBoth(1);
  SmoothingOptions options;
  options.use_calibration_images = false;
  options.smoother.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  const SmoothingRun run = RunSmoothing(pipeline, dataset, b.prepared, target, options, nullptr);
  EXPECT_EQ(run.num_measurements, static_cast<int>(b.prepared.measurements.size()));
  EXPECT_TRUE(run.summary.usable) << run.summary.message;
}

TEST(SmootherConfig, ValuesLandAndMistakesNameTheirPlace) {
  const MappingConfig c = LoadMappingConfigFromString(
      "smoother:\n"
      "  use_calibration_images: false\n"
      "  alternative_starts: false\n"
      "  joint_camera_covariance: true\n"
      "  measurements: poses\n"
      "  robot_poses: keyframes\n"
      "  intrinsics: prior\n"
      "  initialization: ekf\n"
      "  linear_solver: sparse_schur\n"
      "  chordal_start: false\n"
      "  max_iterations: 7\n",
      "map.yaml");
  EXPECT_FALSE(c.smoothing.use_calibration_images);
  EXPECT_FALSE(c.smoothing.alternative_starts);
  EXPECT_TRUE(c.smoothing.joint_camera_covariance);
  EXPECT_EQ(c.smoothing.smoother.measurements, SmootherMeasurements::kRelativePoses);
  EXPECT_EQ(c.smoothing.smoother.robot_poses, SmootherRobotPoses::kKeyframes);
  EXPECT_EQ(c.smoothing.smoother.intrinsics, SmootherIntrinsics::kFreeWithPrior);
  EXPECT_EQ(c.smoothing.smoother.initialization, SmootherInitialization::kFilter);
  EXPECT_EQ(c.smoothing.smoother.linear_solver, SmootherLinearSolver::kSparseSchur);
  EXPECT_EQ(c.smoothing.smoother.max_iterations, 7);
  EXPECT_FALSE(c.smoothing.smoother.chordal_start);
  // Defaults: the offline settings.
  const MappingConfig d = LoadMappingConfigFromString("{}", "map.yaml");
  EXPECT_TRUE(d.smoothing.use_calibration_images);
  EXPECT_TRUE(d.smoothing.alternative_starts);
  EXPECT_FALSE(d.smoothing.joint_camera_covariance);
  EXPECT_EQ(d.smoothing.smoother.intrinsics, SmootherIntrinsics::kFree);
  EXPECT_TRUE(d.smoothing.smoother.chordal_start);

  const auto error = [](const std::string& yaml) -> std::string {
    try {
      LoadMappingConfigFromString(yaml, "map.yaml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  using ::testing::MatchesRegex;
  EXPECT_THAT(error("smoother:\n  solver: qr\n"),
              MatchesRegex("map\\.yaml:2:3: .*unknown key 'solver'.*"));
  EXPECT_THAT(error("smoother:\n  linear_solver: qr\n"),
              MatchesRegex("map\\.yaml:2:18: .*must be one of .*sparse_schur.*got 'qr'.*"));
  EXPECT_THAT(error("smoother:\n  max_iterations: 0\n"),
              MatchesRegex("map\\.yaml:2:3: .*max_iterations = 0: must be in \\[1, 100000\\].*"));
  EXPECT_THAT(error("smoother:\n  num_threads: 100000\n"),
              MatchesRegex("map\\.yaml:2:3: .*num_threads = 100000: must be in \\[1, 256\\].*"));
}

}  // namespace
}  // namespace camnet
