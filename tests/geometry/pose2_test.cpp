// Specification of SE(2): angle wrapping, compose/inverse/between identities,
// agreement with the same operations on the lifted SE(3) poses, and the
// parameter Jacobians.

#include "camnet/geometry/pose2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "camnet/geometry/pose3.h"
#include "geometry_test_util.h"

namespace camnet {
namespace {

using testing::JacobianNear;
using testing::kPi;
using testing::kRandomPoints;
using testing::MaxAbsDiff;
using testing::NumericJacobian;
using testing::Uniform;

Pose2 RandomPose2(std::mt19937_64& rng) {
  return Pose2{Uniform(rng, -10, 10), Uniform(rng, -10, 10), Uniform(rng, -kPi, kPi)};
}

// Pose2 difference as (dx, dy, wrapped dtheta): the metric the Jacobians are in.
Vec3 Diff(const Pose2& a, const Pose2& b) {
  return Vec3(a.x - b.x, a.y - b.y, WrapAngle(a.theta - b.theta));
}

Pose2 AddParams(const Pose2& p, const Vec3& d) {
  return Pose2{p.x + d.x(), p.y + d.y(), p.theta + d.z()};
}

void ExpectPose2Near(const Pose2& a, const Pose2& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(WrapAngle(a.theta - b.theta), 0.0, tol);
}

TEST(WrapAngleTest, KeepsAnglesAlreadyInRange) {
  EXPECT_EQ(WrapAngle(0.0), 0.0);
  EXPECT_EQ(WrapAngle(1.0), 1.0);
  EXPECT_EQ(WrapAngle(-1.0), -1.0);
  EXPECT_EQ(WrapAngle(1e-300), 1e-300);
  EXPECT_EQ(WrapAngle(kPi), kPi);
  const double just_above_minus_pi = std::nextafter(-kPi, 0.0);
  EXPECT_EQ(WrapAngle(just_above_minus_pi), just_above_minus_pi);
}

TEST(WrapAngleTest, MinusPiMapsToPlusPi) {
  // The interval is half-open, (-pi, pi], so the seam has one representative.
  EXPECT_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(-3.0 * kPi), kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-15);
}

TEST(WrapAngleTest, FullTurnsVanish) {
  EXPECT_EQ(WrapAngle(2.0 * kPi), 0.0);
  EXPECT_EQ(WrapAngle(-2.0 * kPi), 0.0);
  EXPECT_NEAR(WrapAngle(0.5 + 2.0 * kPi), 0.5, 1e-15);
  EXPECT_NEAR(WrapAngle(0.5 - 20.0 * kPi), 0.5, 1e-14);
  EXPECT_NEAR(WrapAngle(kPi + 0.25), -kPi + 0.25, 1e-15);
}

TEST(WrapAngleTest, LandsInHalfOpenIntervalAndPreservesTheDirection) {
  std::mt19937_64 rng(20);
  for (int i = 0; i < 1000; ++i) {
    const double angle = Uniform(rng, -1e4, 1e4);
    const double wrapped = WrapAngle(angle);
    EXPECT_GT(wrapped, -kPi);
    EXPECT_LE(wrapped, kPi);
    EXPECT_NEAR(std::cos(wrapped), std::cos(angle), 1e-11);
    EXPECT_NEAR(std::sin(wrapped), std::sin(angle), 1e-11);
  }
}

TEST(WrapAngleTest, NonFiniteGivesNaN) {
  EXPECT_TRUE(std::isnan(WrapAngle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(WrapAngle(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(WrapAngle(-std::numeric_limits<double>::infinity())));
}

TEST(Pose2Test, VectorRoundTripWrapsTheta) {
  const Pose2 p = Pose2FromVector(Vec3(1.0, 2.0, 2.0 * kPi + 0.5));
  EXPECT_EQ(p.x, 1.0);
  EXPECT_EQ(p.y, 2.0);
  EXPECT_NEAR(p.theta, 0.5, 1e-15);
  EXPECT_EQ(ToVector(p), Vec3(p.x, p.y, p.theta));
}

TEST(Pose2Test, ComposeMovesAlongTheRotatedAxes) {
  // Facing +y at (1, 2), stepping 1 m forward and 0.5 m left lands at (0.5, 3).
  const Pose2 w_a{1.0, 2.0, kPi / 2};
  const Pose2 a_b{1.0, 0.5, kPi / 2};
  const Pose2 w_b = Compose(w_a, a_b);
  ExpectPose2Near(w_b, Pose2{0.5, 3.0, kPi}, 1e-15);
  EXPECT_GT(w_b.theta, -kPi);
}

TEST(Pose2Test, GroupIdentities) {
  std::mt19937_64 rng(21);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose2 a = RandomPose2(rng);
    const Pose2 b = RandomPose2(rng);
    const Pose2 c = RandomPose2(rng);
    ExpectPose2Near(Compose(a, Inverse(a)), Pose2{}, 1e-13);
    ExpectPose2Near(Compose(Inverse(a), a), Pose2{}, 1e-13);
    ExpectPose2Near(Inverse(Inverse(a)), a, 1e-13);
    ExpectPose2Near(Compose(Compose(a, b), c), Compose(a, Compose(b, c)), 1e-12);
    ExpectPose2Near(Between(a, b), Compose(Inverse(a), b), 1e-13);
    ExpectPose2Near(Compose(a, Between(a, b)), b, 1e-12);
    ExpectPose2Near(Inverse(Compose(a, b)), Compose(Inverse(b), Inverse(a)), 1e-12);
    for (const Pose2& p : {Compose(a, b), Inverse(a), Between(a, b)}) {
      EXPECT_GT(p.theta, -kPi);
      EXPECT_LE(p.theta, kPi);
    }
  }
}

TEST(Pose2Test, AgreesWithLiftedSe3Operations) {
  std::mt19937_64 rng(22);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose2 a = RandomPose2(rng);
    const Pose2 b = RandomPose2(rng);
    const Pose3 A = Lift(a);
    const Pose3 B = Lift(b);
    EXPECT_LT(MaxAbsDiff(Lift(Compose(a, b)).matrix(), (A * B).matrix()), 1e-13);
    EXPECT_LT(MaxAbsDiff(Lift(Inverse(a)).matrix(), A.inverse().matrix()), 1e-13);
    EXPECT_LT(MaxAbsDiff(Lift(Between(a, b)).matrix(), (A.inverse() * B).matrix()), 1e-13);
    ExpectPose2Near(ProjectToPose2(Lift(a)), a, 1e-15);
  }
}

TEST(Pose2Test, LiftIsPlanarRotationAboutWorldZ) {
  const Pose2 p{1.5, -2.0, 0.7};
  const Pose3 T = Lift(p);
  EXPECT_EQ(T.translation(), Vec3(1.5, -2.0, 0.0));
  EXPECT_LT(MaxAbsDiff(T.linear() * Vec3::UnitZ(), Vec3::UnitZ()), 1e-16);
  EXPECT_LT(MaxAbsDiff(T.linear() * Vec3::UnitX(), Vec3(std::cos(0.7), std::sin(0.7), 0.0)), 1e-16);
}

TEST(Pose2Test, ProjectToPose2KeepsHeadingOfSlightlyTiltedPose) {
  // A 1 deg roll (e.g. an uneven floor) must not change x, y or the heading.
  Pose3 T = Lift(Pose2{2.0, 3.0, -2.5});
  T.linear() = T.linear() * Eigen::AngleAxisd(0.0175, Vec3::UnitX()).toRotationMatrix();
  T.translation().z() = 0.05;
  ExpectPose2Near(ProjectToPose2(T), Pose2{2.0, 3.0, -2.5}, 1e-15);
}

TEST(Pose2Test, ComposeJacobiansMatchNumericDerivatives) {
  std::mt19937_64 rng(23);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose2 a = RandomPose2(rng);
    const Pose2 b = RandomPose2(rng);
    const auto num_a = NumericJacobian<3, 3>(
        a, [&](const Pose2& p) { return Compose(p, b); }, AddParams, Diff);
    const auto num_b = NumericJacobian<3, 3>(
        b, [&](const Pose2& p) { return Compose(a, p); }, AddParams, Diff);
    EXPECT_TRUE(JacobianNear(ComposeJacobianLeft(a, b), num_a));
    EXPECT_TRUE(JacobianNear(ComposeJacobianRight(a, b), num_b));
  }
}

TEST(Pose2Test, InverseAndBetweenJacobiansMatchNumericDerivatives) {
  std::mt19937_64 rng(24);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose2 a = RandomPose2(rng);
    const Pose2 b = RandomPose2(rng);
    const auto num_inv = NumericJacobian<3, 3>(
        a, [](const Pose2& p) { return Inverse(p); }, AddParams, Diff);
    const auto num_first = NumericJacobian<3, 3>(
        a, [&](const Pose2& p) { return Between(p, b); }, AddParams, Diff);
    const auto num_second = NumericJacobian<3, 3>(
        b, [&](const Pose2& p) { return Between(a, p); }, AddParams, Diff);
    EXPECT_TRUE(JacobianNear(InverseJacobian(a), num_inv));
    EXPECT_TRUE(JacobianNear(BetweenJacobianFirst(a, b), num_first));
    EXPECT_TRUE(JacobianNear(BetweenJacobianSecond(a, b), num_second));
  }
}

TEST(Pose2Test, JacobiansHoldAcrossTheThetaSeam) {
  // theta = pi - 1e-9: the perturbed results wrap to -pi, the wrapped
  // difference keeps the derivative smooth.
  const Pose2 a{1.0, -1.0, kPi - 1e-9};
  const Pose2 b{0.3, 0.2, 1e-9};
  const auto num_a = NumericJacobian<3, 3>(
      a, [&](const Pose2& p) { return Compose(p, b); }, AddParams, Diff);
  EXPECT_TRUE(JacobianNear(ComposeJacobianLeft(a, b), num_a));
}

TEST(Pose2Test, LiftJacobianMatchesNumericDerivativeInPose3Tangent) {
  std::mt19937_64 rng(25);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose2 p = RandomPose2(rng);
    const auto numeric = NumericJacobian<6, 3>(
        p, [](const Pose2& q) { return Lift(q); }, AddParams,
        [](const Pose3& T1, const Pose3& T0) { return BoxMinus(T1, T0); });
    EXPECT_TRUE(JacobianNear(LiftJacobian(p), numeric));
  }
}

}  // namespace
}  // namespace camnet
