// The smoother's moved-camera test (camnet/pipeline/smoother_move_test.h): the change-point
// statistic against its chi-square law on linear-Gaussian per-pass poses drawn from a known
// covariance, a known move recovered exactly with its non-centrality, the passes and the
// threshold; then the whole test on the small simulated loop against the simulator's truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "camnet/eval/chi2.h"
#include "camnet/eval/metrics.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "camnet/pipeline/pipeline_options.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/pipeline/smoother_move_test.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

// Three cameras with 3, 2 and 1 passes.
const std::vector<int> kCamera = {0, 0, 0, 1, 1, 2};
const std::vector<int> kPass = {0, 1, 2, 0, 1, 0};

// A joint covariance with the correlations a shared robot trajectory gives (every pass pose
// shares a common error, neighbours more), centimetres and milliradians.
Eigen::MatrixXd JointCovariance(std::mt19937_64& rng) {
  const int n = static_cast<int>(kCamera.size());
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd A(6 * n, 6 * n + 6);
  for (int r = 0; r < A.rows(); ++r) {
    for (int c = 0; c < A.cols(); ++c) A(r, c) = normal(rng);
  }
  Eigen::VectorXd scale(6 * n);
  for (int i = 0; i < n; ++i) scale.segment<6>(6 * i) << 0.02, 0.03, 0.002, 0.002, 0.002, 0.005;
  return scale.asDiagonal() * (A * A.transpose() / A.cols()) * scale.asDiagonal();
}

std::vector<Pose3> TruePoses() {
  std::vector<Pose3> truth;
  for (int g = 0; g < 3; ++g) {
    Pose3 T = Pose3::Identity();
    T.linear() = ExpSO3(Vec3(0.3 * g, -0.2, 1.0 + g));
    T.translation() = Vec3(2.0 * g, 1.0 - g, 2.5);
    truth.push_back(T);
  }
  return truth;
}

// Per-pass estimates: each camera's true pose (plus `move` from camera 1's pass 1 on) and an
// error drawn from the joint covariance.
std::vector<Pose3> Draw(const Eigen::MatrixXd& S, std::mt19937_64& rng, const Vec6& move) {
  const Eigen::MatrixXd L = S.llt().matrixL();
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd w(S.rows());
  for (int i = 0; i < w.size(); ++i) w[i] = normal(rng);
  const Eigen::VectorXd e = L * w;
  const std::vector<Pose3> truth = TruePoses();
  std::vector<Pose3> poses;
  for (std::size_t i = 0; i < kCamera.size(); ++i) {
    Pose3 T = truth[kCamera[i]];
    if (kCamera[i] == 1 && kPass[i] >= 1) T = BoxPlus(T, move);
    poses.push_back(BoxPlus(T, e.segment<6>(6 * i)));
  }
  return poses;
}

TEST(PassPoseModel, WithoutAMoveEveryStatisticIsChiSquareWithSixDof) {
  std::mt19937_64 rng(7);
  const Eigen::MatrixXd S = JointCovariance(rng);
  const int kDraws = 4000;
  const double q95 = Chi2Quantile(0.95, 6.0);
  for (int g = 0; g < 2; ++g) {
    std::vector<int> above(2, 0);
    double sum = 0.0;
    int count = 0;
    for (int d = 0; d < kDraws; ++d) {
      const PassPoseModel model(Draw(S, rng, Vec6::Zero()), kCamera, kPass, S);
      const std::vector<ChangePointSplit> splits = model.Splits(g, {});
      ASSERT_EQ(splits.size(), g == 0 ? 2u : 1u);
      for (std::size_t k = 0; k < splits.size(); ++k) {
        above[k] += splits[k].statistic > q95 ? 1 : 0;
        sum += splits[k].statistic;
        ++count;
      }
    }
    // 5 % above the 95 % quantile: binomial sd sqrt(0.05 0.95 / 4000) = 0.0034, 4 sd bands.
    for (std::size_t k = 0; k < (g == 0 ? 2u : 1u); ++k) {
      EXPECT_NEAR(above[k] / static_cast<double>(kDraws), 0.05, 0.014) << "camera " << g;
    }
    // Mean 6, sd of the mean sqrt(12 / count) < 0.055.
    EXPECT_NEAR(sum / count, 6.0, 0.25) << "camera " << g;
  }
}

TEST(PassPoseModel, AMoveWithoutNoiseIsRecoveredWithItsNoncentrality) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd S = JointCovariance(rng);
  const std::vector<Pose3> truth = TruePoses();
  Vec6 move;
  move << 0.2, 0.0, 0.0, 0.0, 0.0, 0.0;  // 20 cm along world x
  std::vector<Pose3> poses;
  for (std::size_t i = 0; i < kCamera.size(); ++i) {
    poses.push_back(kCamera[i] == 1 && kPass[i] >= 1 ? BoxPlus(truth[1], move) : truth[kCamera[i]]);
  }
  const PassPoseModel model(poses, kCamera, kPass, S);
  const std::vector<ChangePointSplit> splits = model.Splits(1, {});
  ASSERT_EQ(splits.size(), 1u);
  EXPECT_LT((splits[0].difference - move).norm(), 1e-9);
  EXPECT_NEAR(splits[0].statistic, move.dot(splits[0].covariance.inverse() * move),
              1e-9 * splits[0].statistic);
  // Camera 0 did not move: with camera 1 split, its statistics see nothing.
  for (const ChangePointSplit& s : model.Splits(0, {{1, 1}})) EXPECT_LT(s.statistic, 1e-12);
}

TEST(PassPoseModel, RefusesAMatrixThatIsNotACovariance) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(36, 36);
  S(7, 7) = -1.0;
  EXPECT_THROW(PassPoseModel(std::vector<Pose3>(6, Pose3::Identity()), kCamera, kPass, S),
               std::invalid_argument);
  EXPECT_THROW(PassPoseModel(std::vector<Pose3>(5, Pose3::Identity()), kCamera, kPass,
                             Eigen::MatrixXd::Identity(36, 36)),
               std::invalid_argument);
}

// The passes of kCamera / kPass, 100 s apart, identified as the per-pass solve identifies them.
std::vector<CameraPass> Passes() {
  std::vector<CameraPass> passes;
  for (std::size_t i = 0; i < kCamera.size(); ++i) {
    CameraPass p;
    p.cam = kCamera[i];
    p.index = kPass[i];
    p.id = p.cam + p.index * kMovedCameraIdStride;
    p.t_begin_ns = (100 * p.index + 10 * p.cam) * 1'000'000'000LL;
    p.t_end_ns = p.t_begin_ns + 5'000'000'000LL;
    p.num_measurements = 10;
    passes.push_back(p);
  }
  return passes;
}

// The noise-free per-pass poses with camera 1 moved by 20 cm at its pass 1.
std::vector<Pose3> MovedCameraOne() {
  const std::vector<Pose3> truth = TruePoses();
  Vec6 move;
  move << 0.2, 0.0, 0.0, 0.0, 0.0, 0.0;
  std::vector<Pose3> poses;
  for (std::size_t i = 0; i < kCamera.size(); ++i) {
    poses.push_back(kCamera[i] == 1 && kPass[i] >= 1 ? BoxPlus(truth[1], move) : truth[kCamera[i]]);
  }
  return poses;
}

std::vector<int> PassIds() {
  std::vector<int> ids;
  for (const CameraPass& p : Passes()) ids.push_back(p.id);
  return ids;
}

TEST(DecideMoves, TheStatisticScreensAndTheLikelihoodRatioConfirms) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd S = JointCovariance(rng);
  const std::vector<CameraPass> passes = Passes();
  const std::vector<Pose3> poses = MovedCameraOne();
  const SmootherMoveTestOptions options;
  const std::int64_t t_after = passes[4].t_begin_ns;  // camera 1, pass 1

  // The statistic alone: camera 1 at its pass 1, the statistic as the evidence.
  const PassMoveTest alone = DecideMoves(passes, PassIds(), poses, S, options);
  ASSERT_EQ(alone.moves.size(), 1u);
  EXPECT_EQ(alone.moves[0].cam, 1);
  EXPECT_EQ(alone.moves[0].t_onset_ns, t_after);
  const ChangePointSplit& split = alone.cameras[1].splits[alone.cameras[1].split];
  EXPECT_GT(split.statistic, alone.threshold);
  EXPECT_EQ(alone.moves[0].median_chi2, split.statistic);

  // A likelihood ratio under the threshold refuses every candidate: no move.
  std::vector<CameraSplit> asked;
  const PassMoveTest refused =
      DecideMoves(passes, PassIds(), poses, S, options,
                  [&](const std::vector<CameraSplit>& found, const CameraSplit& candidate) {
                    EXPECT_TRUE(found.empty());
                    asked.push_back(candidate);
                    return 1.0;
                  });
  EXPECT_TRUE(refused.moves.empty());
  ASSERT_FALSE(asked.empty());
  EXPECT_EQ(asked[0].cam, 1);  // the largest statistic first
  EXPECT_EQ(asked[0].t_onset_ns, t_after);
  EXPECT_EQ(refused.cameras[1].splits[0].likelihood_ratio, 1.0);
  for (const PassMoveTest::Camera& camera : refused.cameras) EXPECT_EQ(camera.split, -1);

  // One over it confirms camera 1; the next round asks with camera 1 found, and the report
  // carries the likelihood ratio.
  std::vector<std::size_t> found_sizes;
  const PassMoveTest confirmed =
      DecideMoves(passes, PassIds(), poses, S, options,
                  [&](const std::vector<CameraSplit>& found, const CameraSplit& candidate) {
                    found_sizes.push_back(found.size());
                    if (!found.empty()) {
                      EXPECT_EQ(found[0].cam, 1);
                      EXPECT_EQ(found[0].t_onset_ns, t_after);
                    }
                    return candidate.cam == 1 ? 100.0 : 0.5;
                  });
  ASSERT_EQ(confirmed.moves.size(), 1u);
  EXPECT_EQ(confirmed.moves[0].cam, 1);
  EXPECT_EQ(confirmed.moves[0].median_chi2, 100.0);
  EXPECT_EQ(found_sizes.front(), 0u);

  // The diagnostic asks for every split of the first round (camera 0: two, camera 1: one).
  SmootherMoveTestOptions all = options;
  all.all_likelihood_ratios = true;
  int calls = 0;
  const PassMoveTest every =
      DecideMoves(passes, PassIds(), poses, S, all,
                  [&](const std::vector<CameraSplit>& found, const CameraSplit&) {
                    calls += found.empty() ? 1 : 0;
                    return 0.0;
                  });
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(every.moves.empty());
  for (const ChangePointSplit& s : every.cameras[0].splits) EXPECT_EQ(s.likelihood_ratio, 0.0);
}

TEST(ChangePointThreshold, IsTheBonferroniQuantileOfChiSquareSix) {
  // Printed tables: chi-square(6) at 0.999 is 22.458, at 0.9999 27.856.
  EXPECT_NEAR(ChangePointThreshold(1e-3, 1), 22.458, 1e-3);
  EXPECT_NEAR(ChangePointThreshold(1e-3, 10), 27.856, 1e-3);
  EXPECT_THROW(ChangePointThreshold(0.0, 3), std::invalid_argument);
  EXPECT_THROW(ChangePointThreshold(0.01, 0), std::invalid_argument);
}

TEST(FindCameraPasses, SplitsAtGapsAndMergesShortPasses) {
  SmootherMoveTestOptions options;
  options.pass_gap_s = 30.0;
  options.min_pass_measurements = 3;
  std::vector<RelativePoseMeasurement> z;
  const auto at = [&](int cam, double t_s) {
    RelativePoseMeasurement m;
    m.cam = cam;
    m.t_ns = static_cast<std::int64_t>(t_s * 1e9);
    z.push_back(m);
  };
  // Camera 3: passes at 0-2 s, 100-102 s, a lone image at 200 s (merged into the one before),
  // 300-302 s. Camera 5: one pass.
  for (double t : {0.0, 1.0, 2.0, 100.0, 101.0, 102.0, 200.0, 300.0, 301.0, 302.0}) at(3, t);
  for (double t : {50.0, 51.0, 52.0, 53.0}) at(5, t);
  std::sort(z.begin(), z.end(), [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
  const std::vector<CameraPass> passes = FindCameraPasses(z, options);
  ASSERT_EQ(passes.size(), 4u);
  EXPECT_EQ(passes[0].cam, 3);
  EXPECT_EQ(passes[1].num_measurements, 4);  // 100-102 s and the lone 200 s
  EXPECT_EQ(passes[1].t_end_ns, 200'000'000'000);
  EXPECT_EQ(passes[2].id, 3 + 2 * kMovedCameraIdStride);
  EXPECT_EQ(passes[3].cam, 5);
  EXPECT_EQ(passes[3].id, 5);
  EXPECT_EQ(PassIdentity(passes, 3, 150'000'000'000), 3 + kMovedCameraIdStride);
  EXPECT_EQ(PassIdentity(passes, 3, 301'000'000'000), 3 + 2 * kMovedCameraIdStride);
  EXPECT_EQ(PassIdentity(passes, 5, 52'000'000'000), 5);
  at(kMovedCameraIdStride, 400.0);
  EXPECT_THROW(FindCameraPasses(z, options), std::invalid_argument);
}

// The whole test on the small loop (seed 1): camera 1 bumped 20 cm along world y between its
// passes is found at its second pass and mapped before and after; the clean run reports nothing.
SessionOptions WithSmootherMoveTest() {
  SessionOptions options;
  options.config.smoothing.move_test.enabled = true;
  return options;
}

TEST(SmootherMoveTest, AMovedCameraIsFoundAtItsPassAndMappedBeforeAndAfter) {
  constexpr std::uint64_t kSeed = 1;
  const ScenarioRun clean = RunScenario(testing::SmallLoop(), kSeed);
  SessionOptions every_ratio = WithSmootherMoveTest();
  every_ratio.config.smoothing.move_test.all_likelihood_ratios = true;
  const MappingOutcome clean_map = RunMapping(clean.dataset, {}, every_ratio, true);
  ASSERT_TRUE(clean_map.session.smoother && clean_map.session.smoother->move_test);
  EXPECT_TRUE(clean_map.session.smoother->run.results.camera_moves.empty());
  EXPECT_GT(clean_map.session.smoother->move_test->num_tests, 0);
  // Each split's model holds the one without it (the split camera's two poses equal), and its
  // solve starts there: its cost is never higher, so no likelihood ratio is negative.
  int ratios = 0;
  for (const PassMoveTest::Camera& camera : clean_map.session.smoother->move_test->cameras) {
    for (const ChangePointSplit& split : camera.splits) {
      EXPECT_GE(split.likelihood_ratio, -1e-6) << "camera " << camera.cam;
      ratios += std::isnan(split.likelihood_ratio) ? 0 : 1;
    }
  }
  EXPECT_EQ(ratios, clean_map.session.smoother->move_test->num_tests);

  Scenario scenario = testing::SmallLoop();
  CameraMove move;
  move.cam = 1;
  move.t_s = 250.0;  // its passes: calibration at about 116 s, the second at about 359 s
  move.translation_m = Eigen::Vector3d(0.0, 0.2, 0.0);
  scenario.options.faults.camera_moves = {move};
  const ScenarioRun moved = RunScenario(scenario, kSeed);
  ASSERT_EQ(moved.camera_moves.size(), 1u);
  const std::int64_t t_move = moved.camera_moves[0].t_ns;

  const MappingOutcome outcome = RunMapping(moved.dataset, {}, WithSmootherMoveTest(), true);
  const SmoothingRun& smoothed = *outcome.session.smoother;
  const MappingResults& results = smoothed.run.results;
  ASSERT_EQ(results.camera_moves.size(), 1u);
  const CameraMoveReport& report = results.camera_moves[0];
  EXPECT_EQ(report.cam, 1);
  EXPECT_EQ(report.new_cam, 1 + kMovedCameraIdStride);
  // The first pass after the move: it starts after the move and within one lap of it.
  EXPECT_GE(report.t_onset_ns, t_move);
  EXPECT_LT(report.t_onset_ns - t_move, 150'000'000'000);
  EXPECT_GT(report.median_chi2, smoothed.move_test->threshold);
  // The report carries the likelihood ratio of two nonlinear solves. The small loop is nearly
  // linear at its odometry noise, so it agrees with the statistic from the per-pass solve's
  // covariance, a separate computation (41.1 and 42.8 here).
  const PassMoveTest::Camera& tested =
      *std::find_if(smoothed.move_test->cameras.begin(), smoothed.move_test->cameras.end(),
                    [](const PassMoveTest::Camera& c) { return c.cam == 1; });
  ASSERT_GE(tested.split, 0);
  const ChangePointSplit& split = tested.splits[tested.split];
  EXPECT_EQ(report.median_chi2, split.likelihood_ratio);
  EXPECT_NEAR(split.likelihood_ratio, split.statistic, 0.15 * split.statistic);

  // Both identities mapped, one lens: the old one where the camera was, the new one moved by
  // about the true move (the robot's error common to both mostly cancels).
  const CameraPoseEstimate* before = results.estimate.FindCamera(1);
  const CameraPoseEstimate* after = results.estimate.FindCamera(1 + kMovedCameraIdStride);
  ASSERT_NE(before, nullptr);
  ASSERT_NE(after, nullptr);
  ASSERT_TRUE(before->intrinsics && after->intrinsics);
  EXPECT_EQ(before->intrinsics->camera.params, after->intrinsics->camera.params);
  const Eigen::Vector3d true_move = moved.camera_moves[0].T_world_cam_after.translation() -
                                    moved.dataset.groundtruth->cameras[1].T_world_cam.translation();
  const Eigen::Vector3d estimated_move =
      after->T_world_cam.translation() - before->T_world_cam.translation();
  EXPECT_LT((estimated_move - true_move).norm(), 0.1)
      << "estimated " << estimated_move.transpose() << ", true " << true_move.transpose();
  // The old identity is not averaged with the new pose: it is as good as on the clean run.
  const MapMetrics metrics =
      ComputeMapMetrics(*moved.dataset.groundtruth, results.estimate, nullptr);
  const MapMetrics clean_metrics = ComputeMapMetrics(
      *clean.dataset.groundtruth, clean_map.session.smoother->run.results.estimate, nullptr);
  EXPECT_LT(metrics.cameras[1].position_error_m,
            1.5 * clean_metrics.cameras[1].position_error_m + 0.03);
}

// The office, camera 2 bumped 20 cm and tilted 1 degree (config/faults/camera_moved_20cm_tilted
// .yaml), seed 3: the move is found, and the split answer maps the network as well as the clean
// run does. Started from the per-pass answer, as it once was, its old identities ended 4.6 m
// off (SE(2)-aligned RMSE) against 0.17 m clean: that start lies in another basin here.
TEST(SmootherMoveTest, TheSplitAnswerOnTheOfficeIsAsGoodAsTheCleanMap) {
  constexpr std::uint64_t kSeed = 3;
  const std::filesystem::path config = testing::SourceDir() / "config";
  Scenario scenario = LoadScenario(config / "office.yaml");
  const ScenarioRun clean = RunScenario(scenario, kSeed);
  LoadFaults(config / "faults" / "camera_moved_20cm_tilted.yaml", &scenario);
  const ScenarioRun moved = RunScenario(scenario, kSeed);
  ASSERT_EQ(moved.camera_moves.size(), 1u);

  const MappingOutcome clean_map = RunMapping(clean.dataset, {}, WithSmootherMoveTest(), true);
  const MappingOutcome outcome = RunMapping(moved.dataset, {}, WithSmootherMoveTest(), true);
  ASSERT_TRUE(clean_map.session.smoother && outcome.session.smoother);
  EXPECT_TRUE(clean_map.session.smoother->run.results.camera_moves.empty());
  const MappingResults& results = outcome.session.smoother->run.results;
  ASSERT_EQ(results.camera_moves.size(), 1u);
  EXPECT_EQ(results.camera_moves[0].cam, 2);
  EXPECT_GE(results.camera_moves[0].t_onset_ns, moved.camera_moves[0].t_ns);

  const double clean_rmse =
      ComputeMapMetrics(*clean.dataset.groundtruth,
                        clean_map.session.smoother->run.results.estimate, nullptr)
          .camera_position_rmse_aligned_m;
  const double moved_rmse = ComputeMapMetrics(*moved.dataset.groundtruth, results.estimate, nullptr)
                                .camera_position_rmse_aligned_m;
  EXPECT_LT(moved_rmse, 1.5 * clean_rmse + 0.03) << "clean " << clean_rmse;
}

}  // namespace
}  // namespace camnet
