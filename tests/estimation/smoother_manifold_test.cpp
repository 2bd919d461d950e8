// Specification of the parameter-block manifolds: the SE(3) block moves exactly by camnet's
// BoxPlus (full rotation vector, left perturbation, unlike Ceres' half-angle quaternion
// tangent), the SE(2) block by wrapped addition, and both satisfy Ceres' manifold invariants.

#include "camnet/estimation/smoother/parameter_blocks.h"

#include <ceres/manifold.h>
#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "smoother_test_util.h"

namespace camnet {
namespace {

// The matchers EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD expands to.
using ceres::HasCorrectMinusJacobianAt;
using ceres::HasCorrectPlusJacobianAt;
using ceres::HasCorrectRightMultiplyByPlusJacobianAt;
using ceres::MinusPlusIsIdentityAt;
using ceres::MinusPlusJacobianIsIdentityAt;
using ceres::PlusMinusIsIdentityAt;
using ceres::XMinusXIsZeroAt;
using ceres::XPlusZeroIsXAt;
using Vector = Eigen::VectorXd;
using testing::kPi;
using testing::RandomPose2;
using testing::RandomPose3;
using testing::RandomTangent;

Vector ToVector(const Pose3Block& b) { return Eigen::Map<const Vector>(b.data(), b.size()); }

TEST(Pose3ManifoldTest, PlusIsCamnetBoxPlus) {
  const std::unique_ptr<ceres::Manifold> manifold(NewPose3Manifold());
  ASSERT_EQ(manifold->AmbientSize(), 7);
  ASSERT_EQ(manifold->TangentSize(), 6);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose3 T = RandomPose3(rng);
    const Vec6 xi = RandomTangent(rng, 2.0, kPi - 0.01);
    const Pose3Block x = ToBlock(T);
    Pose3Block x_plus;
    ASSERT_TRUE(manifold->Plus(x.data(), xi.data(), x_plus.data()));
    const Pose3 expected = BoxPlus(T, xi);
    const Pose3 actual = Pose3FromBlock(x_plus.data());
    EXPECT_LT((actual.translation() - expected.translation()).norm(), 1e-14);
    EXPECT_LT((actual.linear() - expected.linear()).norm(), 1e-14);
    EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(x_plus.data() + 3).norm(), 1.0, 1e-15);

    Vec6 minus;
    ASSERT_TRUE(manifold->Minus(x_plus.data(), x.data(), minus.data()));
    EXPECT_LT((minus - BoxMinus(expected, T)).norm(), 1e-10);
    EXPECT_LT((minus - xi).norm(), 1e-10);
  }
}

TEST(Pose3ManifoldTest, SatisfiesCeresManifoldInvariants) {
  const std::unique_ptr<ceres::Manifold> manifold_ptr(NewPose3Manifold());
  const ceres::Manifold& manifold = *manifold_ptr;
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector x = ToVector(ToBlock(RandomPose3(rng)));
    Vector y = ToVector(ToBlock(RandomPose3(rng)));
    // Minus returns the rotation vector with angle <= pi (camnet's BoxMinus), so
    // Plus(x, Minus(y, x)) is y's rotation in the quaternion hemisphere nearest x's: q or -q,
    // the same rotation. Ceres' invariant compares coefficients, so y is given in that one.
    const Eigen::Quaterniond q_x(x.tail<4>()), q_y(y.tail<4>());
    if ((q_y * q_x.conjugate()).w() < 0.0) y.tail<4>() = -y.tail<4>();
    const Vector delta = RandomTangent(rng, 1.0, 2.0);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
  }
}

TEST(Pose3ManifoldTest, TinyStepsKeepFullPrecision) {
  // Steps at the end of a solve are ~1e-10 rad; they must not be rounded away.
  const std::unique_ptr<ceres::Manifold> manifold(NewPose3Manifold());
  std::mt19937_64 rng(13);
  const Pose3 T = RandomPose3(rng);
  Vec6 xi = Vec6::Zero();
  xi.tail<3>() = Vec3(3e-11, -2e-11, 1e-11);
  const Pose3Block x = ToBlock(T);
  Pose3Block x_plus;
  ASSERT_TRUE(manifold->Plus(x.data(), xi.data(), x_plus.data()));
  Vec6 minus;
  ASSERT_TRUE(manifold->Minus(x_plus.data(), x.data(), minus.data()));
  EXPECT_LT((minus - xi).norm(), 1e-15);
}

TEST(Pose2ManifoldTest, AddsAndWrapsTheHeading) {
  const std::unique_ptr<ceres::Manifold> manifold(NewPose2Manifold());
  ASSERT_EQ(manifold->AmbientSize(), 3);
  ASSERT_EQ(manifold->TangentSize(), 3);
  const double x[3] = {1.0, 2.0, 3.0};
  const double delta[3] = {0.5, -0.25, 0.5};
  double x_plus[3];
  ASSERT_TRUE(manifold->Plus(x, delta, x_plus));
  EXPECT_DOUBLE_EQ(x_plus[0], 1.5);
  EXPECT_DOUBLE_EQ(x_plus[1], 1.75);
  EXPECT_NEAR(x_plus[2], 3.5 - 2.0 * kPi, 1e-15);
  double minus[3];
  ASSERT_TRUE(manifold->Minus(x_plus, x, minus));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(minus[k], delta[k], 1e-15);
}

TEST(Pose2ManifoldTest, SatisfiesCeresManifoldInvariants) {
  const std::unique_ptr<ceres::Manifold> manifold_ptr(NewPose2Manifold());
  const ceres::Manifold& manifold = *manifold_ptr;
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 a = RandomPose2(rng);
    const Pose2 b = RandomPose2(rng);
    const Vector x = Eigen::Vector3d(a.x, a.y, a.theta);
    const Vector y = Eigen::Vector3d(b.x, b.y, b.theta);
    const Vector delta = Eigen::Vector3d(0.3, -0.2, 0.4);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
  }
}

TEST(ParameterBlocksTest, Pose3BlockRoundTripsAndNormalizes) {
  std::mt19937_64 rng(15);
  const Pose3 T = RandomPose3(rng);
  Pose3Block b = ToBlock(T);
  EXPECT_LT((Pose3FromBlock(b.data()).matrix() - T.matrix()).norm(), 1e-14);
  for (int k = 3; k < 7; ++k) b[k] *= 1.001;  // a solver's rounding drift, exaggerated
  EXPECT_LT((Pose3FromBlock(b.data()).linear() - T.linear()).norm(), 1e-14);
}

}  // namespace
}  // namespace camnet
