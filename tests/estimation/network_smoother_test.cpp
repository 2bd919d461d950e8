// The camera-network smoother against simulator truth and against the paper's EKF on the same
// synthetic runs (network_smoother_test_scene.h): accuracy of the trajectory and the cameras,
// the gauge, keyframes, the pose-graph mode, the incremental mode, and input errors.

#include "camnet/estimation/smoother/network_smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/geometry/pose3.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::Ate;
using smoother_testing::FeedScene;
using smoother_testing::LargestCameraOffsetInSigmas;
using smoother_testing::MakeScene;
using smoother_testing::PerStep;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

double CameraPositionRmse(const Scene& scene, const Estimator& estimator) {
  double sum = 0.0;
  int n = 0;
  for (const auto& camera : scene.cameras) {
    if (!estimator.HasCamera(camera.cam)) continue;
    sum += (estimator.CameraPose(camera.cam).translation() - camera.T_world_cam.translation())
               .squaredNorm();
    ++n;
  }
  return std::sqrt(sum / n);
}

SmootherOptions DefaultTestOptions() {
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  return options;
}

TEST(NetworkSmootherTest, BeatsTheEkfOnTrajectoryAndCameras) {
  // Three seeds of a two-lap run with four cameras: between cameras the EKF can only dead
  // reckon, the smoother uses the observations on both sides. The acceptance asks for
  // ATE <= 0.5x the EKF's on the office scenario; this small run asks the same.
  double ekf_ate = 0.0, smoother_ate = 0.0, ekf_cam = 0.0, smoother_cam = 0.0;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    SceneOptions scene_options;
    scene_options.seed = seed;
    const Scene scene = MakeScene(scene_options);
    Ekf ekf(scene.start, Mat3::Zero(), scene.t0_ns);
    const std::vector<Pose2> filtered = FeedScene(scene, ekf);
    NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target,
                             DefaultTestOptions());
    FeedScene(scene, smoother);
    ASSERT_EQ(smoother.Cameras().size(), scene.cameras.size());
    const SmootherSummary summary = smoother.Solve();
    ASSERT_TRUE(summary.usable) << summary.message;
    EXPECT_TRUE(summary.covariance_ok) << summary.message;
    EXPECT_GT(summary.num_corner_residuals, 1000);
    ekf_ate += Ate(scene, filtered);
    smoother_ate += Ate(scene, PerStep(smoother.Trajectory()));
    ekf_cam += CameraPositionRmse(scene, ekf);
    smoother_cam += CameraPositionRmse(scene, smoother);
  }
  RecordProperty("ekf_ate_m", std::to_string(ekf_ate / 3));
  RecordProperty("smoother_ate_m", std::to_string(smoother_ate / 3));
  EXPECT_LT(smoother_ate, 0.5 * ekf_ate)
      << "EKF ATE " << ekf_ate / 3 << " m, smoother " << smoother_ate / 3 << " m";
  EXPECT_LT(smoother_cam, ekf_cam)
      << "EKF camera RMSE " << ekf_cam / 3 << " m, smoother " << smoother_cam / 3 << " m";
}

TEST(NetworkSmootherTest, ConstantGaugeKeepsTheFirstPoseExactly) {
  const Scene scene = MakeScene(SceneOptions{});
  const Pose2 start{0.3, -0.2, 0.4};
  Scene moved = scene;
  moved.start = start;
  NetworkSmoother smoother(start, Mat3::Zero(), scene.t0_ns, &scene.target, DefaultTestOptions());
  FeedScene(moved, smoother);
  smoother.Solve();
  const StampedPose2 first = smoother.Trajectory().front();
  EXPECT_EQ(first.t_ns, scene.t0_ns);
  EXPECT_EQ(first.pose.x, start.x);
  EXPECT_EQ(first.pose.y, start.y);
  EXPECT_EQ(first.pose.theta, start.theta);
}

TEST(NetworkSmootherTest, GaugePriorIsTheFirstPosesMarginal) {
  // Every factor but the prior is invariant to moving the whole map rigidly, so the only
  // absolute information about the first pose is the prior: its marginal covariance after
  // the solve is exactly the prior's, and the pose stays within it.
  const Scene scene = MakeScene(SceneOptions{});
  Mat3 prior;
  prior << 4e-4, 1e-4, 0.0,  //
      1e-4, 9e-4, 2e-5,      //
      0.0, 2e-5, 1e-4;
  NetworkSmoother smoother(scene.start, prior, scene.t0_ns, &scene.target, DefaultTestOptions());
  FeedScene(scene, smoother);
  ASSERT_TRUE(smoother.Solve().usable);
  const Mat3 marginal = smoother.RobotCovariances({scene.t0_ns}).front();
  EXPECT_LT((marginal - prior).norm(), 1e-6 * prior.norm()) << marginal;
  const Pose2 first = smoother.Trajectory().front().pose;
  const Vec3 e(first.x - scene.start.x, first.y - scene.start.y,
               WrapAngle(first.theta - scene.start.theta));
  EXPECT_LT(e.dot(prior.inverse() * e), 16.0);
}

TEST(NetworkSmootherTest, KeyframesKeepTheAccuracyWithFewerVariables) {
  SceneOptions scene_options;
  scene_options.seed = 21;
  const Scene scene = MakeScene(scene_options);
  NetworkSmoother every(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target,
                        DefaultTestOptions());
  FeedScene(scene, every);
  ASSERT_TRUE(every.Solve().usable);
  SmootherOptions options = DefaultTestOptions();
  options.robot_poses = SmootherRobotPoses::kKeyframes;
  NetworkSmoother keyframes(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, keyframes);
  ASSERT_TRUE(keyframes.Solve().usable);
  EXPECT_LT(keyframes.NumRobotPoses(), every.NumRobotPoses() / 2);
  // The full-rate trajectory is still one pose per step, and about as good.
  ASSERT_EQ(keyframes.Trajectory().size(), scene.steps.size() + 1);
  const double ate_every = Ate(scene, PerStep(every.Trajectory()));
  const double ate_keyframes = Ate(scene, PerStep(keyframes.Trajectory()));
  EXPECT_LT(ate_keyframes, 1.3 * ate_every + 0.005)
      << "every step " << ate_every << " m, keyframes " << ate_keyframes << " m";
}

TEST(NetworkSmootherTest, PoseGraphModeIsAlsoFarBetterThanTheEkf) {
  SceneOptions scene_options;
  scene_options.seed = 31;
  const Scene scene = MakeScene(scene_options);
  Ekf ekf(scene.start, Mat3::Zero(), scene.t0_ns);
  const double ekf_ate = Ate(scene, FeedScene(scene, ekf));
  SmootherOptions options;
  options.measurements = SmootherMeasurements::kRelativePoses;
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, nullptr, options);
  FeedScene(scene, smoother);
  const SmootherSummary summary = smoother.Solve();
  ASSERT_TRUE(summary.usable);
  EXPECT_EQ(summary.num_corner_residuals, 0);
  EXPECT_GT(summary.num_pose_residuals, 20);
  EXPECT_LT(Ate(scene, PerStep(smoother.Trajectory())), 0.5 * ekf_ate);
}

TEST(NetworkSmootherTest, IncrementalModeSolvesAtEveryNewCamera) {
  SceneOptions scene_options;
  scene_options.seed = 41;
  const Scene scene = MakeScene(scene_options);
  SmootherOptions options = DefaultTestOptions();
  options.incremental = true;
  NetworkSmoother incremental(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  int solves_seen = 0;
  for (const auto& camera : scene.cameras) {
    incremental.SetIntrinsicsPrior(camera.cam, camera.calibration_covariance);
  }
  for (const auto& step : scene.steps) {
    incremental.Propagate(step.t_ns, step.increment, step.increment_covariance);
    for (const auto& image : step.images) {
      const auto z = smoother_testing::MeasurementOf(scene, image);
      if (!z) continue;
      if (incremental.HasCamera(image.cam)) {
        incremental.Observe({*z, &image});
        continue;
      }
      incremental.AddCamera({*z, &image}, &scene.cameras[image.cam].calibrated);
      ++solves_seen;
      // The solve ran now: it knows every camera so far, and its covariance of the new camera
      // is a marginal of the whole history, no larger than the placement's prediction.
      EXPECT_EQ(incremental.LastSummary().num_cameras, solves_seen);
      EXPECT_TRUE(incremental.LastSummary().covariance_ok);
      EXPECT_GT(incremental.CameraCovariance(image.cam).trace(), 0.0);
    }
  }
  EXPECT_EQ(solves_seen, static_cast<int>(scene.cameras.size()));
  // A final on-demand solve lands where the batch smoother does.
  ASSERT_TRUE(incremental.Solve().usable);
  NetworkSmoother batch(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target,
                        DefaultTestOptions());
  FeedScene(scene, batch);
  ASSERT_TRUE(batch.Solve().usable);
  // Within a tenth of a standard deviation: the two stop at slightly different points of the
  // same minimum (the solver's tolerances), not at different minima.
  EXPECT_LT(LargestCameraOffsetInSigmas(scene, incremental, batch), 0.1);
}

TEST(NetworkSmootherTest, CovarianceBetweenSolvesGrowsWithOdometry) {
  const Scene scene = MakeScene(SceneOptions{});
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target,
                           DefaultTestOptions());
  FeedScene(scene, smoother);
  ASSERT_TRUE(smoother.Solve().usable);
  const Mat3 solved = smoother.RobotCovariance();
  const int cam = smoother.Cameras().front();
  const Eigen::Matrix<double, 9, 9> joint_before = smoother.RobotCameraCovariance(cam);
  const Pose2 step{1.0, 0.0, 0.0};
  const Mat3 Q = OdometryModel(OdometryNoise{}).IncrementCovariance(step);
  const Pose2 before = smoother.RobotPose();
  smoother.Propagate(scene.steps.back().t_ns + 1'000'000'000, step, Q);
  // The EKF's prediction from the solved marginal: P' = F P Fᵀ + G Q Gᵀ, cameras untouched.
  const Mat3 F = ComposeJacobianLeft(before, step);
  const Mat3 G = ComposeJacobianRight(before, step);
  EXPECT_LT(
      (smoother.RobotCovariance() - (F * solved * F.transpose() + G * Q * G.transpose())).norm(),
      1e-12);
  EXPECT_LT((smoother.CameraCovariance(cam) - joint_before.bottomRightCorner<6, 6>()).norm(),
            1e-15);
  EXPECT_LT((smoother.RobotCameraCovariance(cam).topRightCorner<3, 6>() -
             F * joint_before.topRightCorner<3, 6>())
                .norm(),
            1e-12);
}

TEST(NetworkSmootherTest, SetInitialEstimateStartsWhereItIsToldAndKeepsTheGauge) {
  const Scene scene = MakeScene(SceneOptions{});
  SmootherOptions options = DefaultTestOptions();
  options.pose_graph_warm_start = false;
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother);
  std::vector<StampedPose2> truth{{scene.t0_ns, Pose2{5.0, 5.0, 1.0}}};  // not the gauge pose
  for (const auto& step : scene.steps) truth.push_back({step.t_ns, step.truth});
  std::map<int, Pose3> cameras;
  for (const auto& camera : scene.cameras) cameras[camera.cam] = camera.T_world_cam;
  smoother.SetInitialEstimate(truth, cameras);
  // Before any solve the estimate is the given start, except the first pose: with a constant
  // gauge it is the world frame's definition.
  const std::vector<StampedPose2> start = smoother.Trajectory();
  EXPECT_DOUBLE_EQ(start.front().pose.x, scene.start.x);
  EXPECT_DOUBLE_EQ(start.front().pose.theta, scene.start.theta);
  EXPECT_NEAR(start.back().pose.x, scene.steps.back().truth.x, 1e-12);
  EXPECT_NEAR(start.back().pose.y, scene.steps.back().truth.y, 1e-12);
  for (const auto& camera : scene.cameras) {
    EXPECT_LT(
        (smoother.CameraPose(camera.cam).translation() - camera.T_world_cam.translation()).norm(),
        1e-12);
  }
  // Started at the truth, the solve is already near its optimum: few iterations, and the
  // same answer as a start from odometry relocalized at the cameras (the chordal start, the
  // default, starts at a lower cost than the truth does: the truth is not the optimum of
  // noisy data).
  const SmootherSummary from_truth = smoother.Solve();
  ASSERT_TRUE(from_truth.usable) << from_truth.message;
  SmootherOptions relocalized = options;
  relocalized.chordal_start = false;
  NetworkSmoother reference(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, relocalized);
  FeedScene(scene, reference);
  const SmootherSummary from_default = reference.Solve();
  ASSERT_TRUE(from_default.usable) << from_default.message;
  EXPECT_NEAR(from_truth.final_cost, from_default.final_cost, 1e-6 * from_default.final_cost);
  EXPECT_LT(from_truth.initial_cost, from_default.initial_cost);

  // Bad input names what is wrong.
  EXPECT_THROW(smoother.SetInitialEstimate({}, {{99, Pose3::Identity()}}), std::invalid_argument);
  Pose3 bad = Pose3::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(smoother.SetInitialEstimate({}, {{scene.cameras[0].cam, bad}}),
               std::invalid_argument);
  EXPECT_THROW(smoother.SetInitialEstimate({{scene.t0_ns, Pose2{std::nan(""), 0.0, 0.0}}}, {}),
               std::invalid_argument);
}

TEST(NetworkSmootherTest, RejectsBadInput) {
  const Scene scene = MakeScene(SceneOptions{});
  // Corner mode needs the target.
  EXPECT_THROW(NetworkSmoother(scene.start, Mat3::Zero(), 0, nullptr), std::invalid_argument);
  SmootherOptions bad;
  bad.pixel_sigma_px = 0.0;
  EXPECT_THROW(NetworkSmoother(scene.start, Mat3::Zero(), 0, &scene.target, bad),
               std::invalid_argument);
  Mat3 indefinite = Mat3::Identity();
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(NetworkSmoother(scene.start, indefinite, 0, &scene.target), std::invalid_argument);

  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target,
                           DefaultTestOptions());
  EXPECT_THROW(smoother.Propagate(scene.t0_ns - 1, Pose2{}, Mat3::Zero()), std::invalid_argument);
  EXPECT_THROW(smoother.Propagate(scene.t0_ns, Pose2{std::nan(""), 0, 0}, Mat3::Zero()),
               std::invalid_argument);
  // Find the first usable image and take it at the wrong time, as an unknown camera, ...
  for (const auto& step : scene.steps) {
    smoother.Propagate(step.t_ns, step.increment, step.increment_covariance);
    for (const auto& image : step.images) {
      const auto z = smoother_testing::MeasurementOf(scene, image);
      if (!z) continue;
      EXPECT_THROW(smoother.Observe({*z, &image}), std::invalid_argument);  // not mapped
      EXPECT_THROW(smoother.AddCamera({*z, &image}, nullptr), std::invalid_argument);
      RelativePoseMeasurement early = *z;
      early.t_ns -= 1;
      EXPECT_THROW(smoother.AddCamera({early, &image}, &scene.cameras[image.cam].calibrated),
                   std::invalid_argument);
      smoother.AddCamera({*z, &image}, &scene.cameras[image.cam].calibrated);
      EXPECT_THROW(smoother.AddCamera({*z, &image}, &scene.cameras[image.cam].calibrated),
                   std::invalid_argument);  // already mapped
      // ... and kFreeWithPrior without a prior refuses to solve.
      EXPECT_THROW(smoother.Solve(), std::invalid_argument);
      smoother.SetIntrinsicsPrior(image.cam, scene.cameras[image.cam].calibration_covariance);
      EXPECT_TRUE(smoother.Solve().usable);
      EXPECT_THROW(smoother.CameraPose(99), std::invalid_argument);
      return;
    }
  }
  FAIL() << "the scene has no usable image";
}

}  // namespace
}  // namespace camnet
