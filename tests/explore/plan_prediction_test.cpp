// The planner's forecast on a belief snapshot: odometry growth along a leg against Monte Carlo
// draws of the odometry model, a visit's update against the information form of the same
// linear-Gaussian measurement, and a new camera's placement against Monte Carlo draws of the
// robot and the first image.

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "camnet/explore/plan_prediction.h"
#include "camnet/geometry/pose3.h"
#include "camnet/world/world_camera.h"

namespace camnet {
namespace {

Eigen::MatrixXd SampleCovariance(const std::vector<Eigen::VectorXd>& xs) {
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(xs[0].size());
  for (const auto& x : xs) mean += x;
  mean /= static_cast<double>(xs.size());
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(mean.size(), mean.size());
  for (const auto& x : xs) c += (x - mean) * (x - mean).transpose();
  return c / static_cast<double>(xs.size() - 1);
}

double RelativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

BeliefSnapshot RobotOnly(const Mat3& P) {
  BeliefSnapshot b;
  b.robot = Pose2{1.0, 2.0, 0.3};
  b.covariance = P;
  return b;
}

TEST(PlanPrediction, OdometryGrowthMatchesDrawsOfTheOdometryModel) {
  PredictionOptions options;
  options.odometry = OdometryNoise{4e-3, 7.76e-3, 3e-3};  // 10x the defaults: a visible spread
  options.step_m = 1.0;
  PlanLeg leg;
  leg.turn_rad = 0.8;
  leg.length_m = 8.0;
  const BeliefSnapshot before = RobotOnly(Mat3::Zero());
  const BeliefSnapshot after = PredictPlan(before, {leg}, options);

  const OdometryModel odometry(options.odometry);
  std::mt19937_64 rng(11);
  std::vector<Eigen::VectorXd> ends;
  for (int n = 0; n < 20000; ++n) {
    Pose2 p = before.robot;
    p = Compose(p, odometry.Sample(IncrementFromTurnAndDistance(leg.turn_rad, 0.0), rng));
    for (int k = 0; k < 8; ++k) {
      p = Compose(p, odometry.Sample(IncrementFromTurnAndDistance(0.0, 1.0), rng));
    }
    ends.push_back(Eigen::Vector3d(p.x, p.y, p.theta));
  }
  EXPECT_LT(RelativeDifference(after.covariance, SampleCovariance(ends)), 0.06);
  EXPECT_NEAR(after.robot.theta, before.robot.theta + 0.8, 1e-12);
}

// A robot and one camera, correlated.
BeliefSnapshot RobotAndCamera() {
  BeliefSnapshot b;
  b.robot = Pose2{0.3, -0.2, 0.5};
  b.cams = {7};
  b.T_world_cam = {LookAtPose(Vec3(1.2, 0.4, 2.2), Vec3(0.3, -0.2, 0.3))};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(9, 9);
  for (int i = 0; i < 81; ++i) A(i / 9, i % 9) = g(rng);
  b.covariance = 0.01 * A * A.transpose() + 1e-4 * Eigen::MatrixXd::Identity(9, 9);
  return b;
}

VisitNoise SomeNoise() {
  VisitNoise n;
  n.per_image = Vec6(1e-5, 1e-5, 4e-5, 1e-4, 1e-4, 2e-5).asDiagonal();
  n.shared = Vec6(2e-5, 2e-5, 1e-4, 1e-5, 1e-5, 1e-5).asDiagonal();
  return n;
}

TEST(PlanPrediction, AVisitIsTheInformationFormUpdate) {
  const BeliefSnapshot before = RobotAndCamera();
  BeliefSnapshot after = before;
  const int images = 12;
  ApplyVisit(&after, 0, SomeNoise(), images);

  const VisitJacobians J = VisitMeasurementJacobians(before.robot, before.T_world_cam[0]);
  Eigen::MatrixXd H(6, 9);
  H << J.robot, J.camera;
  const Mat6 R = SomeNoise().per_image / images + SomeNoise().shared;
  const Eigen::MatrixXd info = before.covariance.inverse() + H.transpose() * R.inverse() * H;
  EXPECT_LT(RelativeDifference(after.covariance, info.inverse()), 1e-8);
  EXPECT_LT(after.covariance.trace(), before.covariance.trace());
}

TEST(PlanPrediction, ANewCameraIsPlacedFromTheRobotAndItsFirstImage) {
  BeliefSnapshot before = RobotOnly(Vec3(0.04, 0.02, 0.01).asDiagonal());
  NewCameraModel model;
  const Pose2 at{1.0, 2.0, 0.3};
  model.T_cam_robot =
      Compose(Inverse(LookAtPose(Vec3(2.0, 2.5, 2.1), Vec3(1.0, 2.0, 0.3))), Lift(at));
  model.noise = SomeNoise();
  PredictionOptions options;
  options.manoeuvre_turn_rad = 0.0;
  options.manoeuvre_images = 30;
  PlanLeg leg;  // found where the robot stands
  leg.new_camera = true;
  const BeliefSnapshot after = PredictPlan(before, {leg}, options, &model);
  ASSERT_EQ(after.NumCameras(), 1);
  EXPECT_EQ(after.cams[0], -1);

  // Draws of the robot and the first image, placed; then the manoeuvre's images as one
  // information-form update.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::LLT<Mat3> Lr(before.covariance.topLeftCorner<3, 3>());
  const Mat6 R0 = model.noise.per_image + model.noise.shared;
  const Eigen::LLT<Mat6> Lz(R0);
  const Pose3 camera = PlaceCamera(before.robot, model.T_cam_robot);
  std::vector<Eigen::VectorXd> draws;
  for (int n = 0; n < 20000; ++n) {
    Vec3 dr;
    Vec6 dz;
    for (int k = 0; k < 3; ++k) dr(k) = g(rng);
    for (int k = 0; k < 6; ++k) dz(k) = g(rng);
    dr = Lr.matrixL() * dr;
    dz = Lz.matrixL() * dz;
    const Pose2 r{before.robot.x + dr(0), before.robot.y + dr(1), before.robot.theta + dr(2)};
    Eigen::VectorXd x(9);
    x << dr, BoxMinus(PlaceCamera(r, BoxPlus(model.T_cam_robot, dz)), camera);
    draws.push_back(x);
  }
  const Eigen::MatrixXd placed = SampleCovariance(draws);
  const VisitJacobians J = VisitMeasurementJacobians(before.robot, camera);
  Eigen::MatrixXd H(6, 9);
  H << J.robot, J.camera;
  const Mat6 R = model.noise.per_image / 30 + model.noise.shared;
  const Eigen::MatrixXd expected = (placed.inverse() + H.transpose() * R.inverse() * H).inverse();
  EXPECT_LT(RelativeDifference(after.covariance, expected), 0.05);
}

// With the shared error held irreducible, no number of visits takes a camera below its bias:
// the camera block stays >= the bias (Loewner order), while the reducible model lets it go.
TEST(PlanPrediction, AnIrreducibleBiasStaysThroughAnyNumberOfVisits) {
  BeliefSnapshot before = RobotAndCamera();
  const VisitNoise noise = SomeNoise();
  const Mat6 bias = CameraBiasCovariance(
      before.T_world_cam[0], PredictVisitMeasurement(before.robot, before.T_world_cam[0]),
      noise.shared);
  before.covariance.block<6, 6>(3, 3) += bias;
  PlanLeg leg;
  leg.camera = 7;
  leg.noise = noise;
  leg.end_pose = before.robot;
  PredictionOptions options;
  options.images_per_visit = 100000;
  options.shared_error_irreducible = true;
  const BeliefSnapshot held = PredictPlan(before, {leg, leg, leg}, options, nullptr, {bias});
  const Eigen::SelfAdjointEigenSolver<Mat6> excess(held.covariance.block<6, 6>(3, 3) - bias);
  EXPECT_GT(excess.eigenvalues().minCoeff(), -1e-12);
  options.shared_error_irreducible = false;
  const BeliefSnapshot reducible = PredictPlan(before, {leg, leg, leg}, options);
  const double reducible_trace = reducible.covariance.block<6, 6>(3, 3).trace();
  const double held_trace = held.covariance.block<6, 6>(3, 3).trace();
  EXPECT_LT(reducible_trace, held_trace);
  options.shared_error_irreducible = true;
  EXPECT_THROW(PredictPlan(before, {leg}, options, nullptr, {bias, bias}), std::invalid_argument);
}

// A robot localized by a camera whose error is mostly its bias: the robot's covariance with the
// camera carries the bias, so taking the bias out of the camera's block alone would leave the
// joint indefinite (and a visit's innovation covariance with it). The forecast stays positive.
TEST(PlanPrediction, HoldingTheBiasOutKeepsTheJointPositive) {
  BeliefSnapshot before = RobotAndCamera();
  const Mat6 bias = Vec6(4e-4, 3e-4, 1e-4, 2e-5, 3e-5, 1e-5).asDiagonal();
  const Mat6 camera = bias + 1e-8 * Mat6::Identity();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix<double, 3, 6> M;
  for (int i = 0; i < 18; ++i) M(i / 6, i % 6) = 3.0 * g(rng);
  before.covariance.setZero();
  before.covariance.topLeftCorner<3, 3>() = M * camera * M.transpose() + 1e-8 * Mat3::Identity();
  before.covariance.block<3, 6>(0, 3) = M * camera;
  before.covariance.block<6, 3>(3, 0) = (M * camera).transpose();
  before.covariance.block<6, 6>(3, 3) = camera;
  // The premise: the camera's block without (nearly all of) its bias, the rest as it was.
  Eigen::MatrixXd naive = before.covariance;
  naive.block<6, 6>(3, 3) -= 0.999 * bias;
  ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(naive).eigenvalues().minCoeff(), 0.0);
  PlanLeg leg;
  leg.camera = 7;
  leg.noise.per_image = 1e-9 * Mat6::Identity();
  leg.noise.shared = bias;
  leg.end_pose = before.robot;
  PredictionOptions options;
  options.shared_error_irreducible = true;
  BeliefSnapshot after;
  ASSERT_NO_THROW(after = PredictPlan(before, {leg, leg}, options, nullptr, {bias}));
  const Eigen::VectorXd eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(after.covariance).eigenvalues();
  EXPECT_GT(eig.minCoeff(), -1e-12 * eig.maxCoeff());
  // It is still a forecast: the visits do not grow the camera's covariance.
  const double trace_after = after.covariance.block<6, 6>(3, 3).trace();
  EXPECT_LE(trace_after, camera.trace() * (1.0 + 1e-9));
}

TEST(PlanPrediction, RefusesALegWithAnUnknownCameraOrNoNewCameraModel) {
  PlanLeg leg;
  leg.camera = 99;
  EXPECT_THROW(PredictPlan(RobotAndCamera(), {leg}, PredictionOptions{}), std::invalid_argument);
  PlanLeg found;
  found.new_camera = true;
  EXPECT_THROW(PredictPlan(RobotAndCamera(), {found}, PredictionOptions{}), std::invalid_argument);
  PredictionOptions bad;
  bad.step_m = 0.0;
  EXPECT_THROW(PredictPlan(RobotAndCamera(), {}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
