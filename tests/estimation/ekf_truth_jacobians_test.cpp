// The ideal EKF (EkfOptions::truth_jacobians): propagation and update with every Jacobian at the
// true state, against a dense textbook filter linearized there; with noise-free data (estimate
// = truth) it is the plain EKF; without a truth it refuses to run.

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <random>
#include <stdexcept>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "camnet/geometry/pose3.h"
#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

using ekf_testing::CameraLookingAt;
using ekf_testing::MapTruth;
using ekf_testing::NoisyMeasurement;
using ekf_testing::RandomCovariance;

// A run past two cameras: the true poses, and the noisy (or exact) odometry and measurements.
struct TruthRun {
  std::shared_ptr<MapTruth> truth = std::make_shared<MapTruth>();
  std::vector<Pose2> increments;
  std::vector<Mat3> increment_covariances;
  Mat6 measurement_covariance;
};

TruthRun MakeRun() {
  TruthRun run;
  std::mt19937_64 rng(2024);
  run.truth->cameras[0] = FromXyzRpy(CameraLookingAt(Vec3(1.0, 2.0, 2.1), Vec3(1.0, 0.0, 0.5)));
  run.truth->cameras[1] = FromXyzRpy(CameraLookingAt(Vec3(3.5, -1.8, 2.2), Vec3(3.0, 0.3, 0.5)));
  run.measurement_covariance = RandomCovariance<6>(rng, 0.003, 0.02);
  Pose2 pose{0.0, 0.0, 0.1};
  run.truth->robot[0] = pose;
  for (int k = 1; k <= 40; ++k) {
    const Pose2 step{0.1, 0.0, k % 10 == 0 ? 0.3 : 0.02};
    pose = Compose(pose, step);
    run.truth->robot[k] = pose;
    run.increments.push_back(step);
    run.increment_covariances.push_back(RandomCovariance<3>(rng, 0.003, 0.01));
  }
  return run;
}

// Feeds the run (measurement of camera 0 at step 5, 1 at 20, updates of both later); with
// `noisy`, odometry and measurements are drawn, otherwise exact.
void Feed(const TruthRun& run, bool noisy, Ekf* ekf, int last_step = 40) {
  std::mt19937_64 rng(7);
  for (int k = 1; k <= last_step; ++k) {
    Pose2 u = run.increments[k - 1];
    if (noisy) {
      const Vec3 n = ekf_testing::SampleGaussian<3>(run.increment_covariances[k - 1], rng);
      u = Pose2{u.x + n[0], u.y + n[1], u.theta + n[2]};
    }
    ekf->Propagate(k, u, run.increment_covariances[k - 1]);
    const Pose2 robot = run.truth->robot.at(k);
    for (int cam : {0, 1}) {
      const bool first = (cam == 0 && k == 5) || (cam == 1 && k == 20);
      const bool later = (cam == 0 && k > 5 && k % 3 == 0) || (cam == 1 && k > 20 && k % 4 == 0);
      if (!first && !later) continue;
      RelativePoseMeasurement z;
      if (noisy) {
        z = NoisyMeasurement(cam, run.truth->cameras.at(cam), robot, run.measurement_covariance,
                             rng);
      } else {
        z.cam = cam;
        z.T_cam_robot = Inverse(run.truth->cameras.at(cam)) * Lift(robot);
        z.covariance = run.measurement_covariance;
      }
      z.t_ns = k;
      if (first) {
        ekf->AugmentCamera(z);
      } else {
        ekf->Update(z);
      }
    }
  }
}

TEST(IdealEkfTest, NoiseFreeDataGivesThePlainFilter) {
  const TruthRun run = MakeRun();
  EkfOptions plain;
  plain.first_estimate_jacobians = false;
  plain.first_estimate_propagation = false;
  EkfOptions ideal;
  ideal.truth_jacobians = true;
  Ekf a(run.truth->robot.at(0), Mat3::Zero(), 0, plain);
  Ekf b(run.truth->robot.at(0), Mat3::Zero(), 0, ideal);
  b.SetTruth(run.truth);
  Feed(run, false, &a);
  Feed(run, false, &b);
  // The estimate never leaves the truth, so "at the latest estimate" is "at the truth".
  const Eigen::MatrixXd& Pa = a.State().Covariance();
  const Eigen::MatrixXd& Pb = b.State().Covariance();
  EXPECT_LT((Pa - Pb).cwiseAbs().maxCoeff(), 1e-12 * Pa.cwiseAbs().maxCoeff());
}

TEST(IdealEkfTest, PropagationAndUpdateAreLinearizedAtTheTruth) {
  const TruthRun run = MakeRun();
  EkfOptions ideal;
  ideal.truth_jacobians = true;
  ideal.gate_chi2 = std::numeric_limits<double>::infinity();
  Ekf ekf(run.truth->robot.at(0), Mat3::Zero(), 0, ideal);
  ekf.SetTruth(run.truth);
  Feed(run, true, &ekf, 29);  // both cameras mapped, the estimate off the truth
  ASSERT_EQ(ekf.State().Dim(), 15);
  const Pose2 estimate = ekf.RobotPose();
  ASSERT_GT(std::abs(estimate.x - run.truth->robot.at(29).x), 1e-4);

  // Propagation: F's heading column is the true step, G turns by the true heading.
  Eigen::MatrixXd P = ekf.State().Covariance();
  const Pose2 u{0.11, 0.01, 0.05};
  const Mat3 Q = run.increment_covariances[29];
  const Pose2 before = run.truth->robot.at(29);
  const Pose2 after = run.truth->robot.at(30);
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(15, 15);
  F.topLeftCorner<3, 3>() = ComposeJacobianLeft(before, Between(before, after));
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(15, 3);
  G.topRows<3>() = ComposeJacobianRight(before, u);
  const Eigen::MatrixXd P_propagated = F * P * F.transpose() + G * Q * G.transpose();
  ekf.Propagate(30, u, Q);
  EXPECT_LT((ekf.State().Covariance() - P_propagated).cwiseAbs().maxCoeff(), 1e-14);

  // Update of camera 1: H at the true robot pose and the true camera.
  P = ekf.State().Covariance();
  const EkfCamera camera = ekf.State().Camera(1);
  const Vec6 true_camera = ToXyzRpy(run.truth->cameras.at(1));
  const RelativePoseJacobians J = PredictRelativePoseJacobians(after, true_camera);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6, 15);
  H.leftCols<3>() = J.robot;
  H.middleCols<6>(camera.offset) = J.camera;
  const Mat6 C = run.measurement_covariance;
  std::mt19937_64 rng(99);
  RelativePoseMeasurement z = NoisyMeasurement(1, run.truth->cameras.at(1), after, C, rng);
  z.t_ns = 30;
  const Eigen::MatrixXd S = H * P * H.transpose() + C;
  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(15, 15) - K * H;
  const Eigen::MatrixXd P_expected = I_KH * P * I_KH.transpose() + K * C * K.transpose();
  const Vec6 r = BoxMinus(z.T_cam_robot, PredictRelativePose(ekf.RobotPose(), camera.xyz_rpy));
  const Eigen::VectorXd dx = K * r;
  const Pose2 robot_before = ekf.RobotPose();
  ASSERT_TRUE(ekf.Update(z).accepted);
  EXPECT_LT((ekf.State().Covariance() - P_expected).cwiseAbs().maxCoeff(),
            1e-10 * P.cwiseAbs().maxCoeff());
  EXPECT_NEAR(ekf.RobotPose().x, robot_before.x + dx[0], 1e-12);
  EXPECT_NEAR(ekf.RobotPose().y, robot_before.y + dx[1], 1e-12);
}

TEST(IdealEkfTest, RefusesToRunWithoutTheTruth) {
  EkfOptions ideal;
  ideal.truth_jacobians = true;
  Ekf ekf(Pose2{}, Mat3::Zero(), 0, ideal);
  EXPECT_THROW(ekf.Propagate(1, Pose2{0.1, 0.0, 0.0}, Mat3::Identity() * 1e-4), std::logic_error);
}

}  // namespace
}  // namespace camnet
