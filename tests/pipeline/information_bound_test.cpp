// The inverse information of the smoother's problem (InformationBound): against the closed
// form of dead reckoning, and against the smoother's own marginals at its answer, from both of
// its algorithms: ceres::Covariance (SPARSE_QR of the Jacobian) and the default sparse Cholesky
// of JᵀJ (each checked against the dense inverse in the smoother's covariance tests).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/geometry/floor_chart.h"
#include "camnet/odometry/odometry_model.h"
#include "camnet/pipeline/information_bound.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::FeedScene;
using smoother_testing::MakeScene;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

double MaxRelative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// A straight drive of N steps of d along x from the origin, no cameras: the problem is
// dead reckoning, linear at the truth (heading 0), and its bound is the propagated odometry
// covariance. Per step the model gives (along, lateral, heading) variances (k_d d, 0, k_drift
// d), and the smoother adds its floor f_m^2, f_m^2, f_r^2. With e_j the heading noise of step
// j: theta_N = sum_j e_j, y_N = sum_j (N - j) d e_j + sum of the lateral noises, x_N = sum of
// the along-track noises.
TEST(InformationBoundTest, DeadReckoningMatchesTheClosedForm) {
  constexpr int N = 60;
  constexpr double d = 0.1;
  const OdometryModel odometry(OdometryNoise{});
  SmootherOptions options;
  options.measurements = SmootherMeasurements::kRelativePoses;  // no target needed
  NetworkSmoother smoother(Pose2{}, Mat3::Zero(), 0, nullptr, options);
  for (int k = 1; k <= N; ++k) {
    const Pose2 step{d, 0.0, 0.0};
    smoother.Propagate(k * 100'000'000LL, step, odometry.IncrementCovariance(step));
  }
  const CramerRaoBound bound = InformationBound(smoother);
  ASSERT_EQ(bound.trajectory.size(), static_cast<std::size_t>(N + 1));
  EXPECT_EQ(bound.trajectory.front().covariance, Mat3::Zero());  // the gauge
  EXPECT_TRUE(bound.cameras.empty());

  const OdometryNoise noise;
  const double f_m2 = options.odometry_min_sigma_m * options.odometry_min_sigma_m;
  const double f_r2 = options.odometry_min_sigma_rad * options.odometry_min_sigma_rad;
  const double along = noise.k_d * d + f_m2;
  const double heading = noise.k_drift * d + f_r2;
  for (int n : {1, 17, N}) {
    double lever2 = 0.0, lever = 0.0;
    for (int j = 1; j <= n; ++j) {
      lever2 += std::pow((n - j) * d, 2);
      lever += (n - j) * d;
    }
    Mat3 expected = Mat3::Zero();
    expected(0, 0) = n * along;
    expected(1, 1) = n * f_m2 + heading * lever2;
    expected(2, 2) = n * heading;
    expected(1, 2) = expected(2, 1) = heading * lever;
    EXPECT_LT(MaxRelative(bound.trajectory[n].covariance, expected), 1e-9) << "after " << n;
  }
}

// At the smoother's answer (no robust loss), the inverse information's blocks are the
// marginals the smoother reports: cameras (box-plus), intrinsics, robot poses. Both of its
// covariance algorithms: an error in the bound's own Jacobian or block inverse would have to be
// repeated in Ceres' SPARSE_QR and in the smoother's Cholesky path to pass.
class SmootherMarginals : public ::testing::TestWithParam<SmootherCovarianceAlgorithm> {};

TEST_P(SmootherMarginals, AreTheBlocksOfTheInverseInformation) {
  SceneOptions scene_options;
  scene_options.laps = 1;
  scene_options.step_m = 0.2;
  scene_options.num_cameras = 3;
  scene_options.seed = 11;
  const Scene scene = MakeScene(scene_options);
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFree;
  options.corner_loss = SmootherLoss::kNone;
  options.covariance_algorithm = GetParam();
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother);
  const SmootherSummary summary = smoother.Solve();
  ASSERT_TRUE(summary.usable && summary.covariance_ok) << summary.message;

  const CramerRaoBound bound = InformationBound(smoother);
  ASSERT_EQ(bound.cameras.size(), 3u);
  EXPECT_EQ(bound.num_corner_residuals, summary.num_corner_residuals);
  double worst = 0.0;
  for (const CameraBound& b : bound.cameras) {
    worst = std::max(worst, MaxRelative(b.pose, smoother.CameraCovariance(b.cam)));
    const Mat6 A = FloorChartFromBoxPlus(smoother.CameraPose(b.cam));
    worst = std::max(worst, MaxRelative(b.pose_floor, A * b.pose * A.transpose()));
    // The intrinsics: k3 is held (zero row and column), the other eight estimated.
    EXPECT_FALSE(b.intrinsics_estimated[8]);
    EXPECT_EQ(b.intrinsics.row(8).cwiseAbs().sum(), 0.0);
    worst = std::max(worst, MaxRelative(b.intrinsics, smoother.IntrinsicsCovarianceOf(b.cam)));
  }
  worst =
      std::max(worst, MaxRelative(bound.trajectory.back().covariance, smoother.RobotCovariance()));
  std::vector<std::int64_t> times;
  for (std::size_t k = 5; k < bound.trajectory.size(); k += 23) {
    times.push_back(bound.trajectory[k].t_ns);
  }
  const std::vector<Mat3> marginals = smoother.RobotCovariances(times);
  for (std::size_t i = 0; i < times.size(); ++i) {
    for (const RobotPoseBound& r : bound.trajectory) {
      if (r.t_ns == times[i]) worst = std::max(worst, MaxRelative(r.covariance, marginals[i]));
    }
  }
  std::cout << "inverse information vs the smoother's marginals: worst relative entry " << worst
            << "\n";
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(InformationBoundTest, SmootherMarginals,
                         ::testing::Values(SmootherCovarianceAlgorithm::kSparseQrSuiteSparse,
                                           SmootherCovarianceAlgorithm::kSparseCholesky),
                         [](const auto& info) {
                           return info.param == SmootherCovarianceAlgorithm::kSparseCholesky
                                      ? std::string("SparseCholesky")
                                      : std::string("CeresSparseQr");
                         });

TEST(InformationBoundTest, AlignedBoundNeedsPosesThatAreVariables) {
  SmootherOptions options;
  options.robot_poses = SmootherRobotPoses::kKeyframes;
  options.measurements = SmootherMeasurements::kRelativePoses;
  NetworkSmoother smoother(Pose2{}, Mat3::Zero(), 0, nullptr, options);
  const OdometryModel odometry(OdometryNoise{});
  for (int k = 1; k <= 30; ++k) {
    const Pose2 step{0.1, 0.0, 0.0};
    smoother.Propagate(k * 100'000'000LL, step, odometry.IncrementCovariance(step));
  }
  EXPECT_THROW(InformationBound(smoother, {1'500'000'000LL}), std::invalid_argument);
  EXPECT_THROW(InformationBound(smoother, {-5}), std::invalid_argument);
  // The keyframes' own times are variables.
  const CramerRaoBound keyframes = InformationBound(smoother);
  ASSERT_GE(keyframes.trajectory.size(), 3u);
  EXPECT_LT(keyframes.trajectory.size(), 10u);
  EXPECT_NO_THROW(
      InformationBound(smoother, {keyframes.trajectory[1].t_ns, keyframes.trajectory.back().t_ns}));
}

}  // namespace
}  // namespace camnet
