// The moved-camera test on the small simulated loop (one seed, against the simulator's truth):
// camera 1 bumped 20 cm between its two passes is reported moved during the second one, after
// the move, with most of its window gated out; from then on its detections build a new
// camera (id + kMovedCameraIdStride) that lands near the camera's new pose, while the old
// identity stays near the pose before the move. The clean run reports nothing.

#include <gtest/gtest.h>

#include "camnet/eval/metrics.h"
#include "camnet/geometry/pose3.h"
#include "camnet/pipeline/pipeline_options.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/sim/scenario_runner.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

constexpr std::uint64_t kSeed = 1;

// The test switched on (it is off by default): 6 of the latest 10 innovations gated out.
SessionOptions WithMoveTest() {
  SessionOptions options;
  options.config.pipeline.move_window = 10;
  options.config.pipeline.move_min_gated = 6;
  return options;
}

TEST(CameraMove, AMovedCameraIsReportedAndSplitAndACleanRunIsNot) {
  const ScenarioRun clean = RunScenario(testing::SmallLoop(), kSeed);
  const MappingOutcome clean_map = RunMapping(clean.dataset, {}, WithMoveTest(), false);
  EXPECT_TRUE(clean_map.session.ekf.results.camera_moves.empty());

  Scenario scenario = testing::SmallLoop();
  CameraMove move;
  move.cam = 1;
  move.t_s = 250.0;  // its passes: calibration at about 116 s, the second at about 359 s
  move.translation_m = Eigen::Vector3d(0.0, 0.2, 0.0);
  scenario.options.faults.camera_moves = {move};
  const ScenarioRun moved = RunScenario(scenario, kSeed);
  ASSERT_EQ(moved.camera_moves.size(), 1u);
  const std::int64_t t_move = moved.camera_moves[0].t_ns;

  const MappingOutcome outcome = RunMapping(moved.dataset, {}, WithMoveTest(), false);
  const MappingResults& results = outcome.session.ekf.results;
  ASSERT_EQ(results.camera_moves.size(), 1u);
  const CameraMoveReport& report = results.camera_moves[0];
  EXPECT_EQ(report.cam, 1);
  EXPECT_EQ(report.new_cam, 1 + kMovedCameraIdStride);
  EXPECT_GE(report.t_onset_ns, t_move);
  EXPECT_GE(report.t_detected_ns, report.t_onset_ns);
  EXPECT_GE(report.gated, 6);
  EXPECT_GT(report.median_chi2, 22.5);  // above the gate

  // The old identity: the pose before the move (the ground truth), as well as the clean run.
  const MapMetrics metrics =
      ComputeMapMetrics(*moved.dataset.groundtruth, results.estimate, nullptr);
  const MapMetrics clean_metrics = ComputeMapMetrics(
      *clean.dataset.groundtruth, clean_map.session.ekf.results.estimate, nullptr);
  ASSERT_EQ(metrics.cameras.size(), 3u);
  EXPECT_LT(metrics.cameras[1].position_error_m,
            1.5 * clean_metrics.cameras[1].position_error_m + 0.02);
  // The new identity: the move between the two identities is the true one (the robot's
  // error, common to both, mostly cancels), not zero.
  const CameraPoseEstimate* after = results.estimate.FindCamera(1 + kMovedCameraIdStride);
  const CameraPoseEstimate* before = results.estimate.FindCamera(1);
  ASSERT_NE(after, nullptr);
  ASSERT_NE(before, nullptr);
  const Eigen::Vector3d true_move = moved.camera_moves[0].T_world_cam_after.translation() -
                                    moved.dataset.groundtruth->cameras[1].T_world_cam.translation();
  const Eigen::Vector3d estimated_move =
      after->T_world_cam.translation() - before->T_world_cam.translation();
  EXPECT_LT((estimated_move - true_move).norm(), 0.1)
      << "estimated " << estimated_move.transpose() << ", true " << true_move.transpose();
  EXPECT_GT(after->num_accepted, 0);
}

TEST(CameraMove, TheTestIsOffByDefault) {
  Scenario scenario = testing::SmallLoop();
  CameraMove move;
  move.cam = 1;
  move.t_s = 250.0;  // its passes: calibration at about 116 s, the second at about 359 s
  move.translation_m = Eigen::Vector3d(0.0, 0.2, 0.0);
  scenario.options.faults.camera_moves = {move};
  const ScenarioRun moved = RunScenario(scenario, kSeed);
  const MappingOutcome outcome = RunMapping(moved.dataset, {}, SessionOptions{}, false);
  EXPECT_TRUE(outcome.session.ekf.results.camera_moves.empty());
  EXPECT_EQ(outcome.session.ekf.results.estimate.FindCamera(1 + kMovedCameraIdStride), nullptr);
  // Its detections after the move are gated out instead.
  EXPECT_GT(outcome.session.ekf.results.estimate.FindCamera(1)->num_rejected, 5);
}

}  // namespace
}  // namespace camnet
