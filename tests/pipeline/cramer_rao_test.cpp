// The Cramér–Rao bound of a simulated run (camnet/pipeline/cramer_rao.h) on the small loop: a
// property of the design (the same for every noise draw), evaluated where the data's corner
// noise is the simulator's, gauge-fixed at the start, and refused where it is not defined.

#include "camnet/pipeline/cramer_rao.h"

#include <gtest/gtest.h>

#include <cmath>

#include "camnet/pipeline/pipeline_config.h"
#include "camnet/target/target_config.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

CramerRaoBound BoundOf(const Dataset& dataset, const SmoothingOptions& options = {}) {
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun prepared = pipeline.Prepare(dataset, {}, target);
  return ComputeCramerRaoBound(pipeline, dataset, prepared, target, options);
}

TEST(CramerRaoBound, IsAPropertyOfTheDesignNotOfTheNoiseDraw) {
  const CramerRaoBound a = BoundOf(testing::SmallLoopDataset(1));
  const CramerRaoBound b = BoundOf(testing::SmallLoopDataset(2));
  ASSERT_EQ(a.cameras.size(), 3u);
  ASSERT_EQ(b.cameras.size(), 3u);
  EXPECT_EQ(a.num_corner_residuals, b.num_corner_residuals);
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    const CameraBound& ca = a.cameras[i];
    const CameraBound& cb = b.cameras[i];
    EXPECT_EQ(ca.cam, cb.cam);
    EXPECT_LT((ca.pose - cb.pose).cwiseAbs().maxCoeff(), 1e-6 * ca.pose.cwiseAbs().maxCoeff());
    EXPECT_LT((ca.intrinsics - cb.intrinsics).cwiseAbs().maxCoeff(),
              1e-6 * ca.intrinsics.cwiseAbs().maxCoeff());
    ASSERT_TRUE(ca.has_position_aligned);
    EXPECT_GT(ca.position_aligned.trace(), 0.0);
    // The truth's own corners carry the simulator's noise (0.3 px): the bound's assumption.
  }
  EXPECT_NEAR(a.corner_residual_rms_px, 0.3, 0.01);
  EXPECT_NEAR(b.corner_residual_rms_px, 0.3, 0.01);
  EXPECT_DOUBLE_EQ(a.pixel_sigma_px, 0.3);
  // One pose per odometry record; the first holds the world frame.
  EXPECT_EQ(a.trajectory.size(), testing::SmallLoopDataset(1).odometry.size());
  EXPECT_EQ(a.trajectory.front().covariance, Mat3::Zero());
  EXPECT_GT(a.trajectory.back().covariance.trace(), 0.0);
}

TEST(CramerRaoBound, RefusesWhatItCannotBound) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun prepared = pipeline.Prepare(dataset, {}, target);
  Dataset no_truth = dataset;
  no_truth.groundtruth.reset();
  EXPECT_THROW(ComputeCramerRaoBound(pipeline, no_truth, prepared, target, SmoothingOptions{}),
               std::invalid_argument);
  SmoothingOptions keyframes;
  keyframes.smoother.robot_poses = SmootherRobotPoses::kKeyframes;
  EXPECT_THROW(BoundOf(testing::SmallLoopDataset(1), keyframes), std::invalid_argument);
  Dataset short_truth = testing::SmallLoopDataset(1);
  short_truth.groundtruth->robot.pop_back();
  EXPECT_THROW(BoundOf(short_truth), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
