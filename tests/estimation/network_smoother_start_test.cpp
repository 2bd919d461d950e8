// Where a re-solve of the smoother starts. It must be able to evaluate every corner at its start,
// or Ceres refuses to begin: a new robot pose that puts the target behind the solved camera that
// saw it is re-placed from that camera's measurement (smoother_start.h). And a new camera can
// close a loop that the solved map, drifted, keeps open: the start must let the solved part
// move.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::LargestCameraOffsetInSigmas;
using smoother_testing::MakeScene;
using smoother_testing::MeasurementOf;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;
using smoother_testing::SceneStep;

SmootherOptions TestOptions() {
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  return options;
}

// Steps begin .. end of the scene; camera `late`'s images only from step `late_from` on.
void Feed(const Scene& scene, std::size_t begin, std::size_t end, NetworkSmoother* smoother,
          int late = -1, std::size_t late_from = 0) {
  for (std::size_t k = begin; k < end; ++k) {
    const SceneStep& step = scene.steps[k];
    smoother->Propagate(step.t_ns, step.increment, step.increment_covariance);
    for (const ImageObservation& image : step.images) {
      if (image.cam == late && k < late_from) continue;
      const auto z = MeasurementOf(scene, image);
      if (!z) continue;
      if (smoother->HasCamera(image.cam)) {
        smoother->Observe({*z, &image});
      } else {
        smoother->AddCamera({*z, &image}, &scene.cameras.at(image.cam).calibrated);
      }
    }
  }
}

// The first lap, solved: every camera is mapped and through a solve.
void FirstLapSolved(const Scene& scene, NetworkSmoother* smoother) {
  for (const auto& camera : scene.cameras) {
    smoother->SetIntrinsicsPrior(camera.cam, camera.calibration_covariance);
  }
  Feed(scene, 0, scene.steps.size() / 2, smoother);
  ASSERT_EQ(smoother->Cameras().size(), scene.cameras.size());
  ASSERT_TRUE(smoother->Solve().usable);
}

TEST(NetworkSmootherStartTest, ANewPoseWithTheTargetBehindASolvedCameraIsPlacedInFrontOfIt) {
  SceneOptions scene_options;
  scene_options.seed = 7;
  const Scene scene = MakeScene(scene_options);
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, TestOptions());
  NetworkSmoother reference(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, TestOptions());
  FirstLapSolved(scene, &smoother);
  FirstLapSolved(scene, &reference);

  // The second lap: the robot passes the solved cameras again, and no new camera starts a
  // pose-graph warm start.
  Feed(scene, scene.steps.size() / 2, scene.steps.size(), &smoother);
  Feed(scene, scene.steps.size() / 2, scene.steps.size(), &reference);
  std::size_t seen = scene.steps.size() / 2;
  while (seen < scene.steps.size() && scene.steps[seen].images.empty()) ++seen;
  ASSERT_LT(seen, scene.steps.size());
  const SceneStep& step = scene.steps[seen];
  const ImageObservation& image = step.images.front();

  // That pose's start: 3 m behind the camera that saw it, on the floor.
  const Pose3 T_world_cam = smoother.CameraPose(image.cam);
  const Vec2 back = -T_world_cam.linear().col(2).head<2>().normalized();
  const Vec2 behind = T_world_cam.translation().head<2>() + 3.0 * back;
  std::vector<StampedPose2> start = smoother.Trajectory();
  bool set = false;
  for (StampedPose2& pose : start) {
    if (pose.t_ns != step.t_ns) continue;
    pose.pose = Pose2{behind.x(), behind.y(), step.truth.theta};
    set = true;
  }
  ASSERT_TRUE(set);
  smoother.SetInitialEstimate(start, {});
  // The premise: at that start every corner of the image is behind the camera.
  const Pose3 T_cam_robot = T_world_cam.inverse() * Lift(smoother.Trajectory()[seen + 1].pose);
  for (const TagObservation& tag : image.tags) {
    for (const Vec3& p_robot : scene.target.CornersInRobot(tag.tag_id)) {
      ASSERT_LT((T_cam_robot * p_robot).z(), 0.0);
    }
  }

  const SmootherSummary summary = smoother.Solve();
  ASSERT_TRUE(summary.usable) << summary.message;
  EXPECT_TRUE(summary.covariance_ok) << summary.message;
  const SmootherSummary expected = reference.Solve();
  ASSERT_TRUE(expected.usable) << expected.message;
  // The optimum the same record reaches from its ordinary start, and the pose near the truth.
  EXPECT_NEAR(summary.final_cost, expected.final_cost, 1e-6 * expected.final_cost);
  const Pose2 solved = smoother.Trajectory()[seen + 1].pose;
  const Pose2 solved_reference = reference.Trajectory()[seen + 1].pose;
  EXPECT_LT(std::hypot(solved.x - solved_reference.x, solved.y - solved_reference.y), 1e-3);
  EXPECT_LT(std::hypot(solved.x - step.truth.x, solved.y - step.truth.y), 0.1);
  EXPECT_LT(std::abs(WrapAngle(solved.theta - step.truth.theta)), 0.03);
  // The marginals the planner asks for are there at the answer.
  EXPECT_TRUE(smoother.RobotCamerasCovariance({image.cam}).allFinite());
}

TEST(NetworkSmootherStartTest, ASolveAtANewCameraClosesTheLoopAsTheBatchSolveDoes) {
  // A 100 m lap with four cameras and twice the default odometry noise (in σ): the cameras of
  // the first lap are mapped, one solve each, from a robot drifting by metres. Camera 3 is
  // seen only on the second lap, after the robot has come back past cameras 0, 1 and 2, so
  // its solve is the first to see the loop closed. Holding the solved map fixed in the
  // pose-graph warm start tore the new poses between the two ends of the loop, and the
  // corner stage stopped 23 m from the batch optimum at its iteration cap.
  SceneOptions scene_options;
  scene_options.seed = 1;
  scene_options.width_m = 30.0;
  scene_options.height_m = 20.0;
  scene_options.odometry_scale = 4.0;
  const Scene scene = MakeScene(scene_options);
  constexpr int kLate = 3;
  const std::size_t second_lap = scene.steps.size() / 2;
  SmootherOptions incremental_options = TestOptions();
  incremental_options.incremental = true;
  NetworkSmoother incremental(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target,
                              incremental_options);
  NetworkSmoother batch(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, TestOptions());
  for (NetworkSmoother* smoother : {&incremental, &batch}) {
    for (const auto& camera : scene.cameras) {
      smoother->SetIntrinsicsPrior(camera.cam, camera.calibration_covariance);
    }
    Feed(scene, 0, scene.steps.size(), smoother, kLate, second_lap);
  }
  ASSERT_EQ(incremental.Cameras().size(), scene.cameras.size());
  const SmootherSummary incremental_summary = incremental.Solve();
  ASSERT_TRUE(incremental_summary.usable) << incremental_summary.message;
  const SmootherSummary batch_summary = batch.Solve();
  ASSERT_TRUE(batch_summary.usable) << batch_summary.message;
  EXPECT_NEAR(incremental_summary.final_cost, batch_summary.final_cost,
              1e-6 * batch_summary.final_cost);
  EXPECT_LT(LargestCameraOffsetInSigmas(scene, incremental, batch), 0.1);
  for (const auto& camera : scene.cameras) {
    const double sigma =
        std::sqrt(batch.CameraCovariance(camera.cam).topLeftCorner<3, 3>().trace());
    // And the batch answer is where the truth is, within its uncertainty.
    EXPECT_LT(
        (batch.CameraPose(camera.cam).translation() - camera.T_world_cam.translation()).norm(),
        3.0 * sigma)
        << "camera " << camera.cam;
  }
}

}  // namespace
}  // namespace camnet
