// The marginals a planner asks for between solves (CamerasCovariance, RobotCamerasCovariance):
// read from the latest solve's factorization while nothing new was recorded, factored anew at
// the current estimate otherwise. Checked against what the smoother carries forward by
// odometry (RobotCovariance, RobotCameraCovariance: an independent code path, EKF-style
// prediction) when the robot only drove: a chain of odometry adds no information about the
// cameras, and the marginal of its end is the prediction.

#include <gtest/gtest.h>

#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::FeedScene;
using smoother_testing::MakeScene;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

Scene TwoLaps(std::uint64_t seed) {
  SceneOptions options;
  options.seed = seed;
  return MakeScene(options);
}

// Drives on by `steps` straight 10 cm odometry steps with no detection.
void DriveBlind(const Scene& scene, NetworkSmoother* smoother, int steps) {
  std::int64_t t = scene.steps.back().t_ns;
  for (int k = 0; k < steps; ++k) {
    t += 300'000'000;
    const Pose2 increment{0.1, 0.0, 0.01};
    Mat3 Q = Mat3::Zero();
    Q.diagonal() << 4e-4, 1e-5, 2e-4;
    smoother->Propagate(t, increment, Q);
  }
}

void ExpectJointMatchesTheCarriedForwardParts(const NetworkSmoother& smoother,
                                              const std::vector<int>& cams,
                                              const Eigen::MatrixXd& cameras_at_solve,
                                              double tolerance) {
  const Eigen::MatrixXd joint = smoother.RobotCamerasCovariance(cams);
  const int n = static_cast<int>(cams.size());
  ASSERT_EQ(joint.rows(), 3 + 6 * n);
  EXPECT_LT(RelativeError(joint.topLeftCorner<3, 3>(), smoother.RobotCovariance()), tolerance);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 9, 9> rc = smoother.RobotCameraCovariance(cams[i]);
    EXPECT_LT(RelativeError(joint.block(0, 3 + 6 * i, 3, 6), rc.topRightCorner<3, 6>()), tolerance)
        << "camera " << cams[i];
  }
  EXPECT_LT(RelativeError(joint.bottomRightCorner(6 * n, 6 * n), cameras_at_solve), tolerance);
  // Symmetric and positive definite, as a covariance must be.
  EXPECT_LT((joint - joint.transpose()).norm(), 1e-12 * joint.norm());
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(joint).info(), Eigen::Success);
}

TEST(NetworkSmootherMarginalsTest, AfterASolveTheyComeFromItsFactorization) {
  const Scene scene = TwoLaps(21);
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother);
  ASSERT_TRUE(smoother.Solve().covariance_ok);
  const std::vector<int> cams = {3, 1};
  const Eigen::MatrixXd cameras = smoother.CamerasCovariance(cams);
  // Right after the solve, every piece is the solve's marginal.
  ExpectJointMatchesTheCarriedForwardParts(smoother, cams, cameras, 1e-9);
  EXPECT_LT(RelativeError(cameras.topLeftCorner<6, 6>(), smoother.CameraCovariance(3)), 1e-9);
}

TEST(NetworkSmootherMarginalsTest, AfterDrivingOnTheyAreFactoredAgainAndAgree) {
  // Every step that moves is a new pose variable: the next question factors the grown problem.
  const Scene scene = TwoLaps(22);
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother);
  ASSERT_TRUE(smoother.Solve().covariance_ok);
  const std::vector<int> cams = {0, 2, 3};
  const Eigen::MatrixXd at_solve = smoother.CamerasCovariance(cams);
  const int poses_before = smoother.NumRobotPoses();
  DriveBlind(scene, &smoother, 20);
  ASSERT_EQ(smoother.NumRobotPoses(), poses_before + 20);
  // The cameras learn nothing from blind driving; the robot's marginal is the prediction (up
  // to the odometry factors' floor, 1e-4 m and rad, which the prediction does not add).
  // (1e-6: another factorization, in another order, of a Hessian whose condition is ~1e10.)
  EXPECT_LT(RelativeError(smoother.CamerasCovariance(cams), at_solve), 1e-6);
  ExpectJointMatchesTheCarriedForwardParts(smoother, cams, at_solve, 1e-4);
}

TEST(NetworkSmootherMarginalsTest, BetweenKeyframesTheRobotRowsFollowThePendingOdometry) {
  // With keyframes, short moves stay pending (no new variable): the joint is the solve's,
  // carried through the pending odometry.
  const Scene scene = TwoLaps(23);
  SmootherOptions options;
  options.robot_poses = SmootherRobotPoses::kKeyframes;
  options.keyframe_distance_m = 5.0;
  options.keyframe_angle_rad = 3.0;
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother);
  ASSERT_TRUE(smoother.Solve().covariance_ok);
  const std::vector<int> cams = {1, 0};
  const Eigen::MatrixXd at_solve = smoother.CamerasCovariance(cams);
  const int poses_before = smoother.NumRobotPoses();
  const Mat3 robot_at_solve = smoother.RobotCovariance();
  DriveBlind(scene, &smoother, 10);
  ASSERT_EQ(smoother.NumRobotPoses(), poses_before);  // 1 m: still pending
  ASSERT_GT(smoother.RobotCovariance().trace(), 1.2 * robot_at_solve.trace());
  ExpectJointMatchesTheCarriedForwardParts(smoother, cams, at_solve, 1e-9);
}

TEST(NetworkSmootherMarginalsTest, UnknownUnsolvedOrRepeatedCamerasAreRefused) {
  const Scene scene = TwoLaps(24);
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target);
  FeedScene(scene, smoother);
  EXPECT_THROW(smoother.RobotCamerasCovariance({0}), std::invalid_argument);  // not solved
  ASSERT_TRUE(smoother.Solve().covariance_ok);
  EXPECT_THROW(smoother.RobotCamerasCovariance({0, 0}), std::invalid_argument);
  EXPECT_THROW(smoother.RobotCamerasCovariance({77}), std::invalid_argument);
  EXPECT_EQ(smoother.RobotCamerasCovariance({}).rows(), 3);
}

TEST(NetworkSmootherMarginalsTest, NothingToEstimateGivesZeroCovariances) {
  // Before any motion or camera, the only pose is the (constant) gauge: nothing is a variable.
  const Scene scene = TwoLaps(25);
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target);
  const SmootherSummary summary = smoother.Solve();
  EXPECT_TRUE(summary.usable) << summary.message;
  EXPECT_TRUE(smoother.RobotCovariance().isZero(0.0));
  EXPECT_TRUE(smoother.RobotCamerasCovariance({}).isZero(0.0));
}

}  // namespace
}  // namespace camnet
