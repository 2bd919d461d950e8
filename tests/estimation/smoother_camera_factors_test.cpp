// Specification of the camera factors: the 6-DOF camera–robot pose factor (pose-graph mode of
// the smoother) and the corner reprojection factor. As for the pose factors: zero at the
// truth, ‖r‖² = eᵀΛe with a non-diagonal Λ and e computed independently (geometry module,
// CameraModel's double projection), and autodiff Jacobians equal to central differences
// through camnet's BoxPlus.

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "camnet/camera/camera_model.h"
#include "camnet/estimation/smoother/camera_robot_pose_factor.h"
#include "camnet/estimation/smoother/corner_reprojection_factor.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "smoother_test_util.h"

namespace camnet {
namespace {

using testing::Block;
using testing::ExpectJacobiansMatchNumeric;
using testing::kPi;
using testing::RandomPose2;
using testing::RandomSpd;
using testing::RandomTangent;
using testing::RandomUnitVector;
using testing::Residual;
using testing::Uniform;

constexpr int kCameraFactorTrials = 100;

// A wall camera 2–3 m from the robot and 1–2 m above the floor, looking at the target (OpenCV
// axes: z forward, y down), with a few degrees of random roll.
Pose3 CameraLookingAt(const Vec3& target, std::mt19937_64& rng) {
  const double azimuth = Uniform(rng, -kPi, kPi);
  const double range = Uniform(rng, 2.0, 3.0);
  const Vec3 position =
      target + Vec3(range * std::cos(azimuth), range * std::sin(azimuth), Uniform(rng, 1.0, 2.0));
  const Vec3 z = (target - position).normalized();
  const Vec3 x = z.cross(Vec3::UnitZ()).normalized();
  const Vec3 y = z.cross(x);
  Pose3 T_world_cam = Pose3::Identity();
  T_world_cam.linear() << x, y, z;
  T_world_cam.linear() =
      T_world_cam.linear() * Eigen::AngleAxisd(Uniform(rng, -0.1, 0.1), Vec3::UnitZ()).matrix();
  T_world_cam.translation() = position;
  return T_world_cam;
}

IntrinsicsVector RandomIntrinsics(std::mt19937_64& rng) {
  IntrinsicsVector p;
  p << Uniform(rng, 700, 900), Uniform(rng, 700, 900), Uniform(rng, 300, 340),
      Uniform(rng, 220, 260), Uniform(rng, -0.3, 0.1), Uniform(rng, -0.1, 0.1),
      Uniform(rng, -2e-3, 2e-3), Uniform(rng, -2e-3, 2e-3), Uniform(rng, -0.05, 0.05);
  return p;
}

Vec3 RandomCorner(std::mt19937_64& rng) {
  return Vec3(Uniform(rng, -0.2, 0.2), Uniform(rng, -0.2, 0.2), Uniform(rng, 0.3, 0.8));
}

// ---- camera–robot pose -----------------------------------------------------------------

struct PoseScene {
  Pose2 T_world_robot;
  Pose3 T_world_cam;
  Pose3 T_cam_robot;  // the noise-free measurement h(X)
};

PoseScene RandomPoseScene(std::mt19937_64& rng) {
  PoseScene s;
  s.T_world_robot = RandomPose2(rng, 3.0);
  s.T_world_cam = CameraLookingAt(Vec3(s.T_world_robot.x, s.T_world_robot.y, 0.5), rng);
  s.T_cam_robot = Compose(Inverse(s.T_world_cam), Lift(s.T_world_robot));
  return s;
}

std::vector<Block> Blocks(const PoseScene& s) {
  return {Block::FromPose3(s.T_world_cam), Block::FromPose2(s.T_world_robot)};
}

TEST(CameraRobotPoseFactorTest, ZeroAtTheTrueMeasurement) {
  std::mt19937_64 rng(51);
  for (int trial = 0; trial < kCameraFactorTrials; ++trial) {
    const PoseScene s = RandomPoseScene(rng);
    const std::unique_ptr<ceres::CostFunction> cost(
        CameraRobotPoseFactor::Create(s.T_cam_robot, Mat6::Identity()));
    EXPECT_LT(Residual(*cost, Blocks(s)).norm(), 1e-12);
  }
}

TEST(CameraRobotPoseFactorTest, ErrorIsTheMeasurementNoiseInTheBoxPlusTangent) {
  // z = h ⊞ ν  ⇒  e = z ⊟ h = ν and ‖r‖² = νᵀ Σ⁻¹ ν, for a non-diagonal Σ.
  std::mt19937_64 rng(52);
  for (int trial = 0; trial < kCameraFactorTrials; ++trial) {
    const PoseScene s = RandomPoseScene(rng);
    const Vec6 noise = RandomTangent(rng, 0.2, 1.0);
    const Pose3 z = BoxPlus(s.T_cam_robot, noise);
    const Mat6 covariance = RandomSpd<6>(rng, 1e-3);
    const Mat6 U = SqrtInformationFromCovariance<6>(covariance);
    const std::unique_ptr<ceres::CostFunction> cost(CameraRobotPoseFactor::Create(z, U));
    const Eigen::VectorXd r = Residual(*cost, Blocks(s));
    const Vec6 e_reference = BoxMinus(z, s.T_cam_robot);
    EXPECT_LT((e_reference - noise).norm(), 1e-10);
    EXPECT_LT((r - U * e_reference).norm(), 1e-9 * (1.0 + r.norm()));
    const double chi2 = noise.dot(covariance.inverse() * noise);
    EXPECT_NEAR(r.squaredNorm(), chi2, 1e-8 * (1.0 + chi2));
  }
}

TEST(CameraRobotPoseFactorTest, JacobiansMatchNumericDifferences) {
  std::mt19937_64 rng(53);
  for (int trial = 0; trial < kCameraFactorTrials; ++trial) {
    const PoseScene s = RandomPoseScene(rng);
    const Pose3 z =
        trial % 2 == 0 ? s.T_cam_robot : BoxPlus(s.T_cam_robot, RandomTangent(rng, 0.2, 1.0));
    const std::unique_ptr<ceres::CostFunction> cost(CameraRobotPoseFactor::Create(
        z, SqrtInformationFromCovariance<6>(RandomSpd<6>(rng, 1e-3))));
    ExpectJacobiansMatchNumeric(*cost, Blocks(s));
  }
}

// ---- corner reprojection ---------------------------------------------------------------

struct CornerScene {
  PoseScene pose;
  CameraModel camera;
  Vec3 p_robot;
  Vec2 uv;  // the noise-free projection
};

CornerScene RandomCornerScene(std::mt19937_64& rng) {
  CornerScene s;
  s.pose = RandomPoseScene(rng);
  s.camera.width = 640;
  s.camera.height = 480;
  s.camera.params = RandomIntrinsics(rng);
  s.p_robot = RandomCorner(rng);
  const Vec3 p_cam = s.pose.T_cam_robot * s.p_robot;
  EXPECT_TRUE(s.camera.Project(p_cam, &s.uv));
  return s;
}

std::vector<Block> Blocks(const CornerScene& s) {
  return {Block::FromPose3(s.pose.T_world_cam), Block::FromPose2(s.pose.T_world_robot),
          Block::FromVector(s.camera.params)};
}

TEST(CornerReprojectionFactorTest, SquaredResidualIsChi2WithNonDiagonalPixelInformation) {
  std::mt19937_64 rng(61);
  for (int trial = 0; trial < kCameraFactorTrials; ++trial) {
    const CornerScene s = RandomCornerScene(rng);
    const Vec2 observed = s.uv + Vec2(Uniform(rng, -2, 2), Uniform(rng, -2, 2));
    const Mat2 information = RandomSpd<2>(rng, 10.0);
    const std::unique_ptr<ceres::CostFunction> cost(CornerReprojectionFactor::Create(
        s.p_robot, observed, SqrtInformationFromInformation<2>(information)));
    const Vec2 e = s.uv - observed;
    const double chi2 = e.dot(information * e);
    EXPECT_NEAR(Residual(*cost, Blocks(s)).squaredNorm(), chi2, 1e-8 * (1.0 + chi2));
  }
}

TEST(CornerReprojectionFactorTest, ZeroAtTheTrueProjection) {
  std::mt19937_64 rng(62);
  for (int trial = 0; trial < kCameraFactorTrials; ++trial) {
    const CornerScene s = RandomCornerScene(rng);
    const std::unique_ptr<ceres::CostFunction> cost(
        CornerReprojectionFactor::Create(s.p_robot, s.uv, Mat2::Identity() / 0.3));
    EXPECT_LT(Residual(*cost, Blocks(s)).norm(), 1e-9);
  }
}

TEST(CornerReprojectionFactorTest, JacobiansMatchNumericDifferences) {
  std::mt19937_64 rng(63);
  for (int trial = 0; trial < kCameraFactorTrials; ++trial) {
    const CornerScene s = RandomCornerScene(rng);
    const Vec2 observed = s.uv + Vec2(Uniform(rng, -2, 2), Uniform(rng, -2, 2));
    const std::unique_ptr<ceres::CostFunction> cost(CornerReprojectionFactor::Create(
        s.p_robot, observed, SqrtInformationFromInformation<2>(RandomSpd<2>(rng, 10.0))));
    ExpectJacobiansMatchNumeric(*cost, Blocks(s));
  }
}

TEST(CornerReprojectionFactorTest, CornerBehindTheCameraFailsTheEvaluation) {
  std::mt19937_64 rng(64);
  CornerScene s = RandomCornerScene(rng);
  // Turn the camera around (half a turn about its y axis): the target is now behind it.
  s.pose.T_world_cam.linear() =
      s.pose.T_world_cam.linear() * Eigen::AngleAxisd(kPi, Vec3::UnitY()).matrix();
  const std::unique_ptr<ceres::CostFunction> cost(
      CornerReprojectionFactor::Create(s.p_robot, s.uv, Mat2::Identity()));
  std::vector<Block> blocks = Blocks(s);
  std::vector<double*> parameters;
  for (Block& b : blocks) parameters.push_back(b.values.data());
  double residual[2];
  EXPECT_FALSE(cost->Evaluate(parameters.data(), residual, nullptr));
}

}  // namespace
}  // namespace camnet
