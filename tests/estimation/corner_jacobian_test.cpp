// Specification of the corner reprojection factor's closed-form Jacobian: at random points it
// equals the automatic differentiation of the same functor (CreateAutoDiff, the reference) to
// 1e-9 relative to the Jacobian's size, in every ambient component (the quaternion's four
// included), for typical webcams, for corners near the image border and under strong
// distortion; the residuals agree to rounding; constant blocks (null Jacobian pointers) are
// skipped and the others are computed as with every block variable.

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>
#include <stdexcept>

#include "camnet/camera/camera_model.h"
#include "camnet/estimation/smoother/corner_reprojection_factor.h"
#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "smoother_test_util.h"

namespace camnet {
namespace {

using testing::RandomPose2;
using testing::RandomSpd;
using testing::RowMatrix;
using testing::Uniform;

constexpr int kTrials = 500;
constexpr std::array<int, 3> kBlockSizes = {kPose3BlockSize, kPose2BlockSize, kNumIntrinsics};

struct Point {
  std::array<double, kPose3BlockSize> camera;
  std::array<double, kPose2BlockSize> robot;
  std::array<double, kNumIntrinsics> intrinsics;
  Vec3 p_robot;
  Vec2 observed;
};

// Every block's ambient Jacobian and the residual of `cost` at `point`.
struct Evaluation {
  Vec2 residual;
  std::array<RowMatrix, 3> jacobians;
};

Evaluation Evaluate(const ceres::CostFunction& cost, Point point) {
  const std::array<double*, 3> parameters = {point.camera.data(), point.robot.data(),
                                             point.intrinsics.data()};
  Evaluation out;
  std::array<double*, 3> jacobians{};
  for (int k = 0; k < 3; ++k) {
    out.jacobians[k] = RowMatrix::Zero(2, kBlockSizes[k]);
    jacobians[k] = out.jacobians[k].data();
  }
  EXPECT_TRUE(cost.Evaluate(parameters.data(), out.residual.data(), jacobians.data()));
  return out;
}

// A camera 1.5-3 m from the corner, at any orientation that keeps the corner at normalized
// image coordinates (x, y), and a robot pose / corner pair consistent with it.
Point PointAt(const CameraModel& camera, const Vec2& xy, std::mt19937_64& rng) {
  Point point;
  const Pose2 T_world_robot = RandomPose2(rng, 5.0);
  const Vec3 p_robot(Uniform(rng, -0.2, 0.2), Uniform(rng, -0.2, 0.2), Uniform(rng, 0.3, 0.8));
  const Vec3 p_world = Lift(T_world_robot) * p_robot;
  const Vec3 p_cam = Uniform(rng, 1.5, 3.0) * Vec3(xy.x(), xy.y(), 1.0);
  // Any rotation; the translation puts p_world at p_cam.
  Pose3 T_world_cam = Pose3::Identity();
  T_world_cam.linear() = testing::RandomRotation(rng);
  T_world_cam.translation() = p_world - T_world_cam.linear() * p_cam;
  const Pose3Block c = ToBlock(T_world_cam);
  std::copy(c.begin(), c.end(), point.camera.begin());
  // Either hemisphere of the quaternion, as a solver may leave it.
  if (rng() % 2 == 0) {
    for (int k = 3; k < 7; ++k) point.camera[k] = -point.camera[k];
  }
  const Pose2Block r = ToBlock(T_world_robot);
  std::copy(r.begin(), r.end(), point.robot.begin());
  std::copy(camera.params.data(), camera.params.data() + kNumIntrinsics, point.intrinsics.begin());
  point.p_robot = p_robot;
  Vec2 uv;
  EXPECT_TRUE(camera.Project(p_cam, &uv));
  point.observed = uv + Vec2(Uniform(rng, -3, 3), Uniform(rng, -3, 3));
  return point;
}

CameraModel Webcam(std::mt19937_64& rng, bool strong_distortion) {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  if (strong_distortion) {
    // Barrel distortion of a wide lens: ~15-25 % displacement at the image corners.
    camera.params << Uniform(rng, 400, 600), Uniform(rng, 400, 600), Uniform(rng, 300, 340),
        Uniform(rng, 220, 260), Uniform(rng, -0.45, -0.25), Uniform(rng, 0.05, 0.25),
        Uniform(rng, -5e-3, 5e-3), Uniform(rng, -5e-3, 5e-3), Uniform(rng, -0.1, 0.1);
  } else {
    camera.params << Uniform(rng, 700, 900), Uniform(rng, 700, 900), Uniform(rng, 300, 340),
        Uniform(rng, 220, 260), Uniform(rng, -0.3, 0.1), Uniform(rng, -0.1, 0.1),
        Uniform(rng, -2e-3, 2e-3), Uniform(rng, -2e-3, 2e-3), Uniform(rng, -0.05, 0.05);
  }
  return camera;
}

// A pixel within 3 px of the image border (any side, corners included), undistorted to
// normalized coordinates; strong distortion can make the map non-invertible far out, so a
// draw that does not invert is drawn again (deterministically, from the same generator).
Vec2 NearTheBorder(const CameraModel& camera, std::mt19937_64& rng) {
  for (;;) {
    Vec2 uv(Uniform(rng, -0.5, camera.width - 0.5), Uniform(rng, -0.5, camera.height - 0.5));
    const int side = static_cast<int>(rng() % 4);
    const double inset = Uniform(rng, 0.0, 3.0);
    if (side == 0) uv.x() = -0.5 + inset;
    if (side == 1) uv.x() = camera.width - 0.5 - inset;
    if (side == 2) uv.y() = -0.5 + inset;
    if (side == 3) uv.y() = camera.height - 0.5 - inset;
    try {
      const Vec2 xy = camera.UndistortToNormalized(uv);
      Vec2 back;
      if (camera.Project(Vec3(xy.x(), xy.y(), 1.0), &back) && (back - uv).norm() < 1e-6) {
        return xy;
      }
    } catch (const std::runtime_error&) {
    }
  }
}

void ExpectAnalyticMatchesAutoDiff(const Point& point, const Mat2& U) {
  const std::unique_ptr<ceres::CostFunction> analytic(
      CornerReprojectionFactor::Create(point.p_robot, point.observed, U));
  const std::unique_ptr<ceres::CostFunction> autodiff(
      CornerReprojectionFactor::CreateAutoDiff(point.p_robot, point.observed, U));
  const Evaluation a = Evaluate(*analytic, point);
  const Evaluation b = Evaluate(*autodiff, point);
  EXPECT_LT((a.residual - b.residual).norm(), 1e-9 * (1.0 + b.residual.norm()));
  for (int k = 0; k < 3; ++k) {
    const double scale = 1.0 + b.jacobians[k].cwiseAbs().maxCoeff();
    EXPECT_LT((a.jacobians[k] - b.jacobians[k]).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << "block " << k << "\nanalytic:\n"
        << a.jacobians[k] << "\nautodiff:\n"
        << b.jacobians[k];
  }
}

TEST(CornerJacobianTest, MatchesAutoDiffAtRandomPoints) {
  std::mt19937_64 rng(71);
  for (int trial = 0; trial < kTrials; ++trial) {
    const CameraModel camera = Webcam(rng, false);
    const Vec2 xy(Uniform(rng, -0.4, 0.4), Uniform(rng, -0.3, 0.3));
    ExpectAnalyticMatchesAutoDiff(PointAt(camera, xy, rng),
                                  SqrtInformationFromInformation<2>(RandomSpd<2>(rng, 10.0)));
  }
}

TEST(CornerJacobianTest, MatchesAutoDiffNearTheImageBorder) {
  std::mt19937_64 rng(72);
  for (int trial = 0; trial < kTrials; ++trial) {
    const CameraModel camera = Webcam(rng, false);
    ExpectAnalyticMatchesAutoDiff(PointAt(camera, NearTheBorder(camera, rng), rng),
                                  Mat2::Identity() / 0.3);
  }
}

TEST(CornerJacobianTest, MatchesAutoDiffUnderStrongDistortionNearTheBorder) {
  std::mt19937_64 rng(73);
  for (int trial = 0; trial < kTrials; ++trial) {
    const CameraModel camera = Webcam(rng, true);
    const Vec2 xy = trial % 2 == 0 ? NearTheBorder(camera, rng)
                                   : Vec2(Uniform(rng, -0.6, 0.6), Uniform(rng, -0.45, 0.45));
    ExpectAnalyticMatchesAutoDiff(PointAt(camera, xy, rng),
                                  SqrtInformationFromInformation<2>(RandomSpd<2>(rng, 10.0)));
  }
}

TEST(CornerJacobianTest, MatchesAutoDiffForANonUnitQuaternion) {
  // Ceres may evaluate at a point whose quaternion has drifted from unit length by rounding;
  // both must then differentiate the same formula. Scale it by up to ±10 %.
  std::mt19937_64 rng(74);
  for (int trial = 0; trial < 100; ++trial) {
    const CameraModel camera = Webcam(rng, false);
    Point point = PointAt(camera, Vec2(Uniform(rng, -0.4, 0.4), Uniform(rng, -0.3, 0.3)), rng);
    const double scale = Uniform(rng, 0.9, 1.1);
    for (int k = 3; k < 7; ++k) point.camera[k] *= scale;
    ExpectAnalyticMatchesAutoDiff(point, Mat2::Identity() / 0.3);
  }
}

TEST(CornerJacobianTest, ConstantBlocksAreSkipped) {
  // Ceres passes a null Jacobian for a constant block (fixed intrinsics, the gauge pose).
  std::mt19937_64 rng(75);
  const CameraModel camera = Webcam(rng, false);
  Point point = PointAt(camera, Vec2(0.1, -0.05), rng);
  const std::unique_ptr<ceres::CostFunction> cost(
      CornerReprojectionFactor::Create(point.p_robot, point.observed, Mat2::Identity()));
  const Evaluation full = Evaluate(*cost, point);
  for (int skipped = 0; skipped < 3; ++skipped) {
    const std::array<double*, 3> parameters = {point.camera.data(), point.robot.data(),
                                               point.intrinsics.data()};
    std::array<RowMatrix, 3> J;
    std::array<double*, 3> jacobians{};
    for (int k = 0; k < 3; ++k) {
      J[k] = RowMatrix::Constant(2, kBlockSizes[k], 7.0);
      jacobians[k] = k == skipped ? nullptr : J[k].data();
    }
    Vec2 residual;
    ASSERT_TRUE(cost->Evaluate(parameters.data(), residual.data(), jacobians.data()));
    EXPECT_EQ(residual, full.residual);
    for (int k = 0; k < 3; ++k) {
      if (k != skipped) {
        EXPECT_EQ(J[k], full.jacobians[k]) << "block " << k;
      }
    }
  }
}

}  // namespace
}  // namespace camnet
