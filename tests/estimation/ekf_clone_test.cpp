// Delayed camera placement by stochastic cloning: holding a copy of the robot pose changes
// nothing the filter knows until the camera is placed from it; the placement's covariance
// against a Monte-Carlo estimate of (current robot, map, camera placed from the held pose);
// and the point of it, a calibration manoeuvre's heading drift removed from camera and robot
// while the filter stays consistent (Monte Carlo over seeds).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

using ekf_testing::NoisyMeasurement;
using ekf_testing::SampleGaussian;
using ekf_testing::XyzRpyDifference;

Mat6 CloneMeasurementCovariance() {
  Mat6 C = Mat6::Zero();
  C.diagonal() << 2.5e-5, 2.5e-5, 2.25e-4, 2.5e-5, 2.5e-5, 4e-6;
  C(0, 4) = C(4, 0) = 1.2e-5;  // lateral translation vs tilt, as PnP couples them
  C(1, 3) = C(3, 1) = -1.2e-5;
  return C;
}

struct Step {
  Pose2 increment;
  Mat3 covariance;
};

TEST(EkfCloneTest, HoldingAPoseChangesNothingUntilItIsUsed) {
  std::mt19937_64 rng(77);
  const Mat6 C = CloneMeasurementCovariance();
  const Pose2 start{0.2, 0.1, 0.3};
  const Mat3 P0 = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  Ekf with_clone(start, P0, 0);
  Ekf without(start, P0, 0);
  const Vec6 cam0 = ekf_testing::CameraLookingAt(Vec3(2.0, 0.5, 2.2), Vec3(0.2, 0.1, 0.5));
  const RelativePoseMeasurement z0 = NoisyMeasurement(0, FromXyzRpy(cam0), start, C, rng);
  with_clone.AugmentCamera(z0);
  without.AugmentCamera(z0);
  ASSERT_TRUE(with_clone.HoldRobotPose(7));
  EXPECT_EQ(with_clone.State().Dim(), without.State().Dim() + 3);
  ASSERT_NE(with_clone.State().FindClone(7), nullptr);

  // The same odometry and detections of camera 0 into both.
  Pose2 truth = start;
  for (int k = 1; k <= 40; ++k) {
    const Pose2 u{0.05, 0.0, k % 10 == 0 ? 0.5 : 0.02};
    const Mat3 Q = Eigen::Vector3d(4e-5, 4e-5, 1e-4).asDiagonal();
    truth = Compose(truth, u);
    with_clone.Propagate(k, u, Q);
    without.Propagate(k, u, Q);
    if (k % 5 == 0) {
      const RelativePoseMeasurement z = NoisyMeasurement(0, FromXyzRpy(cam0), truth, C, rng);
      with_clone.Update(z);
      without.Update(z);
    }
  }
  // Everything but the clone's rows is the same; the clone moved with the updates only.
  const int n = without.State().Dim();
  const Eigen::MatrixXd P = without.State().Covariance();
  Eigen::MatrixXd P_common(n, n);
  const Eigen::MatrixXd Q = with_clone.State().Covariance();
  const int o = with_clone.State().FindClone(7)->offset;
  ASSERT_EQ(o, n);  // appended after camera 0
  P_common = Q.topLeftCorner(n, n);
  EXPECT_LT((P_common - P).cwiseAbs().maxCoeff(), 1e-14 * P.cwiseAbs().maxCoeff());
  EXPECT_NEAR(with_clone.RobotPose().x, without.RobotPose().x, 1e-12);
  EXPECT_NEAR(with_clone.RobotPose().theta, without.RobotPose().theta, 1e-12);
  EXPECT_LT((with_clone.CameraCovariance(0) - without.CameraCovariance(0)).cwiseAbs().maxCoeff(),
            1e-14);

  // Releasing marginalizes: the state is the clone-free filter's again.
  with_clone.ReleaseRobotPose(7);
  EXPECT_EQ(with_clone.State().Dim(), n);
  EXPECT_EQ(with_clone.State().FindClone(7), nullptr);
  EXPECT_LT((with_clone.State().Covariance() - P).cwiseAbs().maxCoeff(),
            1e-14 * P.cwiseAbs().maxCoeff());
  // And a camera added after the release lands where it would have without the clone.
  const Vec6 cam1 = ekf_testing::CameraLookingAt(Vec3(3.0, 2.5, 2.4), Vec3(1.5, 1.0, 0.5));
  const RelativePoseMeasurement z1 = NoisyMeasurement(1, FromXyzRpy(cam1), truth, C, rng);
  with_clone.AugmentCamera(z1);
  without.AugmentCamera(z1);
  EXPECT_EQ(with_clone.State().Camera(1).offset, without.State().Camera(1).offset);
  EXPECT_LT((with_clone.State().Covariance() - without.State().Covariance()).cwiseAbs().maxCoeff(),
            1e-14 * P.cwiseAbs().maxCoeff());
}

TEST(EkfCloneTest, RejectsMisuse) {
  Ekf ekf(Pose2{0, 0, 0}, Mat3::Zero(), 0);
  std::mt19937_64 rng(3);
  const Vec6 cam = ekf_testing::CameraLookingAt(Vec3(2.0, 0.0, 2.0), Vec3(0, 0, 0.5));
  ASSERT_TRUE(ekf.HoldRobotPose(0));
  EXPECT_THROW(ekf.HoldRobotPose(0), std::invalid_argument);  // one clone per camera
  ekf.Propagate(5, Pose2{0.0, 0.0, 0.3}, Eigen::Vector3d(0, 0, 1e-4).asDiagonal());
  // A measurement from another time than the clone's cannot be placed from it.
  RelativePoseMeasurement z =
      NoisyMeasurement(0, FromXyzRpy(cam), ekf.RobotPose(), CloneMeasurementCovariance(), rng);
  z.t_ns = 5;
  EXPECT_THROW(ekf.AugmentCamera(z), std::invalid_argument);
  EXPECT_NE(ekf.State().FindClone(0), nullptr);  // unchanged
  z.t_ns = 0;
  ekf.AugmentCamera(z);
  EXPECT_EQ(ekf.State().FindClone(0), nullptr);
  EXPECT_EQ(ekf.State().Dim(), 9);
  EXPECT_THROW(ekf.HoldRobotPose(0), std::invalid_argument);  // already mapped
  ekf.ReleaseRobotPose(3);                                    // nothing held: no-op
  EXPECT_EQ(ekf.State().Dim(), 9);
}

// The camera placed from a clone after the robot moved on: its covariance and its
// cross-covariances with the current robot and an earlier camera equal the spread of
// g(robot then, z) when the robot then, the map, the odometry noise since and nu are sampled.
TEST(EkfCloneTest, DelayedPlacementCovarianceMatchesMonteCarlo) {
  std::mt19937_64 rng(2002);
  const Pose2 robot0{0.5, -0.3, 0.7};
  Mat3 P_robot0;
  P_robot0 << 9e-4, 2e-4, 1e-4,  //
      2e-4, 4e-4, -5e-5,         //
      1e-4, -5e-5, 3e-4;
  Ekf ekf(robot0, P_robot0, 0);
  const Mat6 C = CloneMeasurementCovariance();
  const Vec6 camera_a = ekf_testing::CameraLookingAt(Vec3(2.5, 0.5, 2.2), Vec3(0.5, -0.3, 0.5));
  ekf.AugmentCamera(NoisyMeasurement(0, FromXyzRpy(camera_a), robot0, C, rng));
  ekf.Propagate(1, Pose2{0.8, 0.1, 0.3}, Eigen::Vector3d(2e-4, 1e-4, 1e-4).asDiagonal());

  // Hold the pose B will be placed from, then turn and drive (a manoeuvre).
  const Eigen::Matrix<double, 9, 9> P_hold = ekf.State().Covariance().topLeftCorner<9, 9>();
  const Pose2 held = ekf.RobotPose();
  ASSERT_TRUE(ekf.HoldRobotPose(1));
  const std::vector<Step> steps = {
      {Pose2{0.0, 0.0, 1.2}, Eigen::Vector3d(1e-6, 1e-6, 4e-4).asDiagonal()},
      {Pose2{0.3, 0.05, -0.4}, Eigen::Vector3d(1e-4, 5e-5, 2e-4).asDiagonal()},
      {Pose2{0.0, 0.0, 1.6}, Eigen::Vector3d(1e-6, 1e-6, 5e-4).asDiagonal()},
  };
  std::int64_t t = 1;
  for (const Step& s : steps) ekf.Propagate(++t, s.increment, s.covariance);

  const Vec6 camera_b = ekf_testing::CameraLookingAt(Vec3(-1.0, 2.0, 2.4), Vec3(1.0, 0.5, 0.5));
  RelativePoseMeasurement z = NoisyMeasurement(1, FromXyzRpy(camera_b), held, C, rng);
  z.t_ns = 1;
  ekf.AugmentCamera(z);
  ASSERT_EQ(ekf.State().Dim(), 15);  // the clone is gone
  const Eigen::Matrix<double, 15, 15> P = ekf.State().Covariance();
  const Pose2 robot = ekf.RobotPose();
  const Vec6 camera_a_est = ekf.State().Camera(0).xyz_rpy;
  const Vec6 camera_b_est = ekf.State().Camera(1).xyz_rpy;

  constexpr int kSamples = 200000;
  Eigen::Matrix<double, 15, 1> sum = Eigen::Matrix<double, 15, 1>::Zero();
  Eigen::Matrix<double, 15, 15> sum_outer = Eigen::Matrix<double, 15, 15>::Zero();
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Matrix<double, 9, 1> d = SampleGaussian<9>(P_hold, rng);
    const Pose2 held_s{held.x + d[0], held.y + d[1], held.theta + d[2]};
    Pose2 robot_s = held_s;
    for (const Step& step : steps) {
      const Eigen::Vector3d w = SampleGaussian<3>(step.covariance, rng);
      robot_s = Compose(robot_s, Pose2{step.increment.x + w[0], step.increment.y + w[1],
                                       step.increment.theta + w[2]});
    }
    const Pose3 z_s = BoxPlus(z.T_cam_robot, SampleGaussian<6>(C, rng));
    Eigen::Matrix<double, 15, 1> e;
    e[0] = robot_s.x - robot.x;
    e[1] = robot_s.y - robot.y;
    e[2] = WrapAngle(robot_s.theta - robot.theta);
    Vec6 a_s = camera_a_est;
    a_s += d.tail<6>();
    e.segment<6>(3) = XyzRpyDifference(a_s, camera_a_est);
    e.tail<6>() = XyzRpyDifference(CameraFromRelativePose(held_s, z_s), camera_b_est);
    sum += e;
    sum_outer += e * e.transpose();
  }
  const Eigen::Matrix<double, 15, 1> mean = sum / kSamples;
  const Eigen::Matrix<double, 15, 15> P_mc =
      (sum_outer - kSamples * mean * mean.transpose()) / (kSamples - 1);
  double worst_sigmas = 0.0;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j <= i; ++j) {
      const double se = std::sqrt((P(i, i) * P(j, j) + P(i, j) * P(i, j)) / kSamples);
      const double sigmas = std::abs(P_mc(i, j) - P(i, j)) / se;
      worst_sigmas = std::max(worst_sigmas, sigmas);
      EXPECT_LT(sigmas, 5.0) << "entry (" << i << ", " << j << "): filter " << P(i, j)
                             << ", Monte Carlo " << P_mc(i, j);
    }
  }
  std::cout << "delayed placement vs Monte Carlo (" << kSamples << " samples): worst entry off by "
            << worst_sigmas << " standard errors\n";
}

// A rotation-only calibration manoeuvre (four full turns in 90 deg steps, heading sigma 0.14 rad
// from the turns alone) in front of a camera. Placed from the clone, the camera keeps the
// heading uncertainty the robot had when it arrived, and the last image's update takes the
// manoeuvre's drift out of the robot; over many seeds both stay consistent with the truth.
TEST(EkfCloneTest, DelayedPlacementRemovesManoeuvreDriftAndStaysConsistent) {
  constexpr int kSeeds = 400;
  const Mat6 C = CloneMeasurementCovariance();
  const Pose2 arrival{1.0, 2.0, 0.4};
  const Mat3 P_arrival = Eigen::Vector3d(4e-3, 4e-3, 3e-3).asDiagonal();  // ~6 cm, 3 deg
  const Vec6 camera = ekf_testing::CameraLookingAt(Vec3(3.0, 2.5, 2.3), Vec3(1.0, 2.0, 0.5));
  const Mat3 Q_turn = Eigen::Vector3d(1e-8, 1e-8, 7.76e-4 * 0.5 * std::numbers::pi).asDiagonal();
  double nees_robot = 0.0;
  double nees_camera = 0.0;
  double sigma_theta_delayed = 0.0;
  double sigma_theta_immediate = 0.0;
  double sigma_yaw_delayed = 0.0;
  double sigma_yaw_immediate = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937_64 rng(5000 + seed);
    // The true arrival pose is the estimate's plus a draw from its covariance.
    const Eigen::Vector3d d = SampleGaussian<3>(P_arrival, rng);
    Pose2 truth{arrival.x + d[0], arrival.y + d[1], arrival.theta + d[2]};
    // No gate: one correct detection in a thousand fails it, and every seed must count.
    EkfOptions options;
    options.gate_chi2 = std::numeric_limits<double>::infinity();
    Ekf delayed(arrival, P_arrival, 0, options);
    Ekf immediate(arrival, P_arrival, 0, options);
    ASSERT_TRUE(delayed.HoldRobotPose(0));
    RelativePoseMeasurement z_first = NoisyMeasurement(0, FromXyzRpy(camera), truth, C, rng);
    z_first.t_ns = 0;
    std::int64_t t = 0;
    for (int k = 0; k < 16; ++k) {
      const Pose2 u{0.0, 0.0, 0.5 * std::numbers::pi};
      const Eigen::Vector3d w = SampleGaussian<3>(Q_turn, rng);
      truth = Compose(truth, Pose2{u.x + w[0], u.y + w[1], u.theta + w[2]});
      delayed.Propagate(++t, u, Q_turn);
      immediate.Propagate(t, u, Q_turn);
    }
    RelativePoseMeasurement z_last = NoisyMeasurement(0, FromXyzRpy(camera), truth, C, rng);
    z_last.t_ns = t;
    delayed.AugmentCamera(z_first);
    ASSERT_TRUE(delayed.Update(z_last).accepted);
    immediate.AugmentCamera(z_last);

    const Pose2 r = delayed.RobotPose();
    const Eigen::Vector3d e_r(r.x - truth.x, r.y - truth.y, WrapAngle(r.theta - truth.theta));
    nees_robot += e_r.dot(delayed.RobotCovariance().ldlt().solve(e_r));
    const Vec6 e_c = BoxMinus(delayed.CameraPose(0), FromXyzRpy(camera));
    nees_camera += e_c.dot(delayed.CameraCovariance(0).ldlt().solve(e_c));
    sigma_theta_delayed += std::sqrt(delayed.RobotCovariance()(2, 2)) / kSeeds;
    sigma_theta_immediate += std::sqrt(immediate.RobotCovariance()(2, 2)) / kSeeds;
    sigma_yaw_delayed += std::sqrt(delayed.CameraCovariance(0)(5, 5)) / kSeeds;
    sigma_yaw_immediate += std::sqrt(immediate.CameraCovariance(0)(5, 5)) / kSeeds;
  }
  nees_robot /= kSeeds;
  nees_camera /= kSeeds;
  std::cout << "manoeuvre: heading sigma " << sigma_theta_delayed << " rad delayed vs "
            << sigma_theta_immediate << " immediate; camera yaw sigma " << sigma_yaw_delayed
            << " vs " << sigma_yaw_immediate << "; NEES robot " << nees_robot << ", camera "
            << nees_camera << " (" << kSeeds << " seeds)\n";
  // Two-sided 99 % bands of the mean of kSeeds chi-square values (Wilson-Hilferty).
  EXPECT_GT(nees_robot, ekf_testing::Chi2Quantile(0.005, 3.0 * kSeeds) / kSeeds);
  EXPECT_LT(nees_robot, ekf_testing::Chi2Quantile(0.995, 3.0 * kSeeds) / kSeeds);
  EXPECT_GT(nees_camera, ekf_testing::Chi2Quantile(0.005, 6.0 * kSeeds) / kSeeds);
  EXPECT_LT(nees_camera, ekf_testing::Chi2Quantile(0.995, 6.0 * kSeeds) / kSeeds);
  // The manoeuvre alone has sigma sqrt(16 * 7.76e-4 * pi / 2) = 0.14 rad on top of the
  // arrival's 0.055: the delayed filter is back near the arrival's heading uncertainty.
  EXPECT_LT(sigma_theta_delayed, 0.5 * sigma_theta_immediate);
  EXPECT_LT(sigma_yaw_delayed, 0.5 * sigma_yaw_immediate);
}

}  // namespace
}  // namespace camnet
