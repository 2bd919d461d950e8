// Camera augmentation: the new camera's covariance and its cross-covariances with the robot
// and an already mapped camera must equal the spread of T_world_cam = Lift(robot) z^-1 when the
// robot, the existing map and the measurement noise are sampled (Monte Carlo, fixed seed).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <random>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

using ekf_testing::SampleGaussian;
using ekf_testing::XyzRpyDifference;

TEST(EkfAugmentationTest, CovarianceMatchesMonteCarlo) {
  std::mt19937_64 rng(2001);
  const Pose2 robot0{0.5, -0.3, 0.7};
  Mat3 P_robot0;
  P_robot0 << 9e-4, 2e-4, 1e-4,  //
      2e-4, 4e-4, -5e-5,         //
      1e-4, -5e-5, 3e-4;         // about 3 cm, 2 cm, 1 deg
  Ekf ekf(robot0, P_robot0, 0);

  // Camera A enters first, then the robot moves: A and the robot become correlated.
  Mat6 C;
  C.setZero();
  C.diagonal() << 2.5e-5, 2.5e-5, 2.25e-4, 2.5e-5, 2.5e-5, 4e-6;
  C(0, 4) = C(4, 0) = 1.2e-5;  // lateral translation vs tilt, as PnP couples them
  C(1, 3) = C(3, 1) = -1.2e-5;
  const Vec6 camera_a = ekf_testing::CameraLookingAt(Vec3(2.5, 0.5, 2.2), Vec3(0.5, -0.3, 0.5));
  ekf.AugmentCamera(ekf_testing::NoisyMeasurement(0, FromXyzRpy(camera_a), robot0, C, rng));
  ekf.Propagate(1, Pose2{0.8, 0.1, 0.3}, Eigen::Vector3d(2e-4, 1e-4, 1e-4).asDiagonal());

  const Eigen::Matrix<double, 9, 9> P_prior = ekf.State().Covariance().topLeftCorner<9, 9>();
  const Pose2 robot = ekf.RobotPose();

  const Vec6 camera_b = ekf_testing::CameraLookingAt(Vec3(-1.0, 2.0, 2.4), Vec3(1.0, 0.5, 0.5));
  RelativePoseMeasurement z = ekf_testing::NoisyMeasurement(1, FromXyzRpy(camera_b), robot, C, rng);
  ekf.AugmentCamera(z);
  ASSERT_EQ(ekf.State().Dim(), 15);
  const Eigen::Matrix<double, 15, 15> P = ekf.State().Covariance();
  const Vec6 camera_b_est = ekf.State().Camera(1).xyz_rpy;
  // The prior blocks are untouched by the augmentation.
  EXPECT_EQ((P.topLeftCorner<9, 9>() - P_prior).cwiseAbs().maxCoeff(), 0.0);

  // Monte Carlo: sample (robot, A) from the prior and nu from Cw, push through g.
  constexpr int kSamples = 200000;
  Eigen::Matrix<double, 15, 1> sum = Eigen::Matrix<double, 15, 1>::Zero();
  Eigen::Matrix<double, 15, 15> sum_outer = Eigen::Matrix<double, 15, 15>::Zero();
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Matrix<double, 9, 1> d = SampleGaussian<9>(P_prior, rng);
    const Pose2 robot_s{robot.x + d[0], robot.y + d[1], robot.theta + d[2]};
    const Pose3 z_s = BoxPlus(z.T_cam_robot, SampleGaussian<6>(C, rng));
    Eigen::Matrix<double, 15, 1> e;
    e.head<9>() = d;
    e.tail<6>() = XyzRpyDifference(CameraFromRelativePose(robot_s, z_s), camera_b_est);
    sum += e;
    sum_outer += e * e.transpose();
  }
  const Eigen::Matrix<double, 15, 1> mean = sum / kSamples;
  const Eigen::Matrix<double, 15, 15> P_mc =
      (sum_outer - kSamples * mean * mean.transpose()) / (kSamples - 1);

  // Each sample covariance entry has standard error sqrt((P_ii P_jj + P_ij^2) / N) for Gaussian
  // data; allow 5 of them. The rows of camera B hold everything the augmentation computed.
  double worst_sigmas = 0.0;
  for (int i = 9; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) {
      const double se = std::sqrt((P(i, i) * P(j, j) + P(i, j) * P(i, j)) / kSamples);
      const double sigmas = std::abs(P_mc(i, j) - P(i, j)) / se;
      worst_sigmas = std::max(worst_sigmas, sigmas);
      EXPECT_LT(sigmas, 5.0) << "entry (" << i << ", " << j << "): filter " << P(i, j)
                             << ", Monte Carlo " << P_mc(i, j);
    }
  }
  std::cout << "augmentation vs Monte Carlo (" << kSamples << " samples): worst entry off by "
            << worst_sigmas << " standard errors\n";
}

}  // namespace
}  // namespace camnet
