// The measurement model h(r, c) = FromXyzRpy(c)^-1 Lift(r) and the augmentation
// g(r, z) = ToXyzRpy(Lift(r) z^-1): round trip, and analytic Jacobians against numeric ones
// obtained by perturbing through the same conventions the filter uses (additive on (x, y, theta)
// and xyz-rpy, box-plus on z, box-minus on the predicted z). Includes cameras pitched at
// +-89.9999 deg, which look straight down / up.

#include "camnet/estimation/ekf/relative_pose_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

using ekf_testing::NumericJacobian;
using ekf_testing::Uniform;
using ekf_testing::WorstRowRelativeError;
using ekf_testing::XyzRpyDifference;

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kJacobianTolerance = 1e-6;

// [A | B]: each output row's derivatives w.r.t. every input the block touches. Rows are compared
// whole, because a single block's row can be exactly zero (a vertical camera axis in H_robot,
// the roll rate of G_robot) while the same output still depends strongly on other inputs.
Eigen::Matrix<double, 6, 9> Stack(const Eigen::Matrix<double, 6, 3>& A, const Mat6& B) {
  Eigen::Matrix<double, 6, 9> M;
  M << A, B;
  return M;
}

Pose2 Perturbed(const Pose2& r, const Vec3& d) {
  return Pose2{r.x + d[0], r.y + d[1], r.theta + d[2]};
}

// A robot pose and a camera 1-4 m away, 1.5-3 m up, with the given pitch (rad) and random
// roll and yaw.
struct Configuration {
  Pose2 robot;
  Vec6 camera;
};

Configuration RandomConfiguration(std::mt19937_64& rng, double pitch) {
  Configuration config;
  config.robot = ekf_testing::RandomPose2(rng, 5.0);
  const double bearing = Uniform(rng, -std::numbers::pi, std::numbers::pi);
  const double range = Uniform(rng, 1.0, 4.0);
  config.camera << config.robot.x + range * std::cos(bearing),
      config.robot.y + range * std::sin(bearing), Uniform(rng, 1.5, 3.0),
      Uniform(rng, -std::numbers::pi, std::numbers::pi), pitch,
      Uniform(rng, -std::numbers::pi, std::numbers::pi);
  return config;
}

std::vector<Configuration> TestConfigurations() {
  std::mt19937_64 rng(51);
  std::vector<Configuration> configs;
  for (int i = 0; i < 40; ++i) {
    configs.push_back(RandomConfiguration(rng, Uniform(rng, -80.0 * kDegree, 80.0 * kDegree)));
  }
  for (double pitch_deg : {89.9999, -89.9999, 89.0, -89.0}) {
    for (int i = 0; i < 5; ++i) configs.push_back(RandomConfiguration(rng, pitch_deg * kDegree));
  }
  return configs;
}

TEST(EkfRelativePoseModelTest, AugmentationInvertsThePrediction) {
  for (const Configuration& config : TestConfigurations()) {
    const Pose3 z = PredictRelativePose(config.robot, config.camera);
    const Vec6 camera = CameraFromRelativePose(config.robot, z);
    const Pose3 T_expected = FromXyzRpy(config.camera);
    const Vec6 error = BoxMinus(FromXyzRpy(camera), T_expected);
    EXPECT_LT(error.norm(), 1e-12);
    // The prediction is the relative pose computed directly.
    const Pose3 T_direct = T_expected.inverse() * Lift(config.robot);
    EXPECT_LT(BoxMinus(z, T_direct).norm(), 1e-12);
  }
}

TEST(EkfRelativePoseModelTest, MeasurementJacobiansMatchNumeric) {
  double worst = 0.0;
  for (const Configuration& config : TestConfigurations()) {
    const Pose3 h0 = PredictRelativePose(config.robot, config.camera);
    const RelativePoseJacobians H = PredictRelativePoseJacobians(config.robot, config.camera);
    const auto f_robot = [&](const Vec3& d) {
      return BoxMinus(PredictRelativePose(Perturbed(config.robot, d), config.camera), h0);
    };
    const auto f_camera = [&](const Vec6& d) {
      return BoxMinus(PredictRelativePose(config.robot, config.camera + d), h0);
    };
    const auto H_robot = NumericJacobian<6, 3>(f_robot, 1e-4);
    const auto H_camera = NumericJacobian<6, 6>(f_camera, 1e-4);
    const double error = WorstRowRelativeError(Stack(H.robot, H.camera), Stack(H_robot, H_camera));
    worst = std::max(worst, error);
    EXPECT_LT(error, kJacobianTolerance) << "pitch " << config.camera[4] / kDegree;
  }
  std::cout << "H vs numeric, worst row-relative error: " << worst << "\n";
}

TEST(EkfRelativePoseModelTest, AugmentationJacobiansMatchNumeric) {
  std::mt19937_64 rng(52);
  double worst = 0.0;
  for (const Configuration& config : TestConfigurations()) {
    const Pose3 z = BoxPlus(PredictRelativePose(config.robot, config.camera),
                            0.01 * ekf_testing::Normal<6>(rng));
    const Vec6 g0 = CameraFromRelativePose(config.robot, z);
    const CameraFromRelativePoseJacobians G = CameraFromRelativePoseJacobian(config.robot, z);
    // Near +-90 deg pitch, roll and yaw move by (perturbation / cos pitch) and curve on the
    // same scale: the step must shrink with cos(pitch) for the difference to stay linear.
    const double h = 1e-4 * std::min(1.0, 100.0 * std::abs(std::cos(g0[4])));
    const auto f_robot = [&](const Vec3& d) {
      return XyzRpyDifference(CameraFromRelativePose(Perturbed(config.robot, d), z), g0);
    };
    const auto f_measurement = [&](const Vec6& nu) {
      return XyzRpyDifference(CameraFromRelativePose(config.robot, BoxPlus(z, nu)), g0);
    };
    const auto G_robot = NumericJacobian<6, 3>(f_robot, h);
    const auto G_measurement = NumericJacobian<6, 6>(f_measurement, h);
    const double error =
        WorstRowRelativeError(Stack(G.robot, G.measurement), Stack(G_robot, G_measurement));
    worst = std::max(worst, error);
    EXPECT_LT(error, kJacobianTolerance) << "pitch " << g0[4] / kDegree;
  }
  std::cout << "G vs numeric, worst row-relative error: " << worst << "\n";
}

TEST(EkfRelativePoseModelTest, AugmentationJacobianRefusesExactlyVerticalCamera) {
  const Pose2 robot{0.5, -0.2, 0.3};
  Vec6 camera;
  camera << 0.5, -0.2, 2.5, 0.0, 0.5 * std::numbers::pi, 0.0;
  const Pose3 z = PredictRelativePose(robot, camera);
  EXPECT_THROW(CameraFromRelativePoseJacobian(robot, z), std::domain_error);
  // The measurement Jacobian has no such singularity.
  const RelativePoseJacobians H = PredictRelativePoseJacobians(robot, camera);
  EXPECT_TRUE(H.camera.allFinite());
}

}  // namespace
}  // namespace camnet
