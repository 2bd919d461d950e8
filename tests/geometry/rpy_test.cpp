// Specification of Z-Y-X roll-pitch-yaw: the composition order, round trips
// (including next to and at gimbal lock) and the rate <-> tangent maps.

#include "camnet/geometry/rpy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/so3.h"
#include "geometry_test_util.h"

namespace camnet {
namespace {

using testing::JacobianNear;
using testing::kPi;
using testing::kRandomPoints;
using testing::MaxAbsDiff;
using testing::NumericJacobian;
using testing::Uniform;

// Elementary rotations written out by hand, independent of the code under test.
Mat3 Rx(double a) {
  Mat3 R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
Mat3 Ry(double a) {
  Mat3 R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}
Mat3 Rz(double a) {
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

Vec3 RandomRpy(std::mt19937_64& rng) {
  return Vec3(Uniform(rng, -kPi, kPi), Uniform(rng, -kPi / 2, kPi / 2), Uniform(rng, -kPi, kPi));
}

Vec3 WrapRpyDiff(const Vec3& a, const Vec3& b) {
  return Vec3(WrapAngle(a.x() - b.x()), WrapAngle(a.y() - b.y()), WrapAngle(a.z() - b.z()));
}

TEST(RpyTest, RotationIsRzRyRx) {
  std::mt19937_64 rng(30);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 rpy = RandomRpy(rng);
    const Mat3 expected = Rz(rpy.z()) * Ry(rpy.y()) * Rx(rpy.x());
    EXPECT_LT(MaxAbsDiff(RotationFromRpy(rpy), expected), 1e-15);
  }
}

TEST(RpyTest, EachAngleTurnsAboutItsAxis) {
  // Yaw turns x toward y (about world z), pitch turns z toward x, roll turns y toward z.
  EXPECT_LT(MaxAbsDiff(RotationFromRpy(Vec3(0, 0, kPi / 2)) * Vec3::UnitX(), Vec3::UnitY()), 1e-15);
  EXPECT_LT(MaxAbsDiff(RotationFromRpy(Vec3(0, kPi / 2, 0)) * Vec3::UnitZ(), Vec3::UnitX()), 1e-15);
  EXPECT_LT(MaxAbsDiff(RotationFromRpy(Vec3(kPi / 2, 0, 0)) * Vec3::UnitY(), Vec3::UnitZ()), 1e-15);
}

TEST(RpyTest, RoundTripAtRandomAngles) {
  std::mt19937_64 rng(31);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 rpy = RandomRpy(rng);
    const Vec3 back = RpyFromRotation(RotationFromRpy(rpy));
    // Roll and yaw come from atan2 of matrix entries of size cos(pitch): near gimbal lock their
    // rounding error grows as eps / cos(pitch) (a draw 1e-4 rad from -pi/2 is off by 1.3e-12
    // in the clang build), so the bound carries that term.
    const double tolerance = 1e-12 + 1e-15 / std::abs(std::cos(rpy.y()));
    EXPECT_LT(MaxAbsDiff(WrapRpyDiff(back, rpy), Vec3::Zero()), tolerance) << rpy.transpose();
  }
}

TEST(RpyTest, OutputRangesAndAnglesOutsideThem) {
  // Any angles give back an equivalent rotation with pitch in [-pi/2, pi/2].
  std::mt19937_64 rng(32);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 rpy = testing::UniformVec3(rng, -10, 10);
    const Mat3 R = RotationFromRpy(rpy);
    const Vec3 back = RpyFromRotation(R);
    EXPECT_GE(back.y(), -kPi / 2);
    EXPECT_LE(back.y(), kPi / 2);
    for (double a : {back.x(), back.z()}) {
      EXPECT_GT(a, -kPi);
      EXPECT_LE(a, kPi);
    }
    EXPECT_LT(MaxAbsDiff(RotationFromRpy(back), R), 1e-14);
  }
}

// Pitch a hair away from +-90 deg: cos(pitch) is tiny, so roll and yaw are
// individually ill-conditioned, but the rotation and the pitch are not.
class RpyNearGimbalTest : public ::testing::TestWithParam<double> {};

TEST_P(RpyNearGimbalTest, RotationAndPitchSurviveTheRoundTrip) {
  const double offset = GetParam();
  std::mt19937_64 rng(33);
  for (double sign : {1.0, -1.0}) {
    for (int i = 0; i < kRandomPoints; ++i) {
      const double pitch = sign * (kPi / 2 - offset);
      const Vec3 rpy(Uniform(rng, -kPi, kPi), pitch, Uniform(rng, -kPi, kPi));
      const Mat3 R = Rz(rpy.z()) * Ry(rpy.y()) * Rx(rpy.x());
      const Vec3 back = RpyFromRotation(R);
      EXPECT_NEAR(back.y(), pitch, 1e-9) << "offset " << offset;
      EXPECT_LT(MaxAbsDiff(RotationFromRpy(back), R), 1e-12) << "offset " << offset;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(MicroradiansFromVertical, RpyNearGimbalTest,
                         ::testing::Values(1e-6, 1e-7, 1e-9));

TEST(RpyTest, ExactGimbalLockPutsTheCombinedAngleInYaw) {
  std::mt19937_64 rng(34);
  for (double sign : {1.0, -1.0}) {
    for (int i = 0; i < kRandomPoints; ++i) {
      const double roll = Uniform(rng, -kPi, kPi);
      const double yaw = Uniform(rng, -kPi, kPi);
      const Mat3 R = Rz(yaw) * Ry(sign * kPi / 2) * Rx(roll);
      const Vec3 back = RpyFromRotation(R);
      EXPECT_EQ(back.x(), 0.0);
      EXPECT_NEAR(back.y(), sign * kPi / 2, 1e-15);
      // At pitch +90 deg only yaw - roll is observable, at -90 deg only yaw + roll.
      EXPECT_NEAR(WrapAngle(back.z() - (yaw - sign * roll)), 0.0, 1e-12);
      EXPECT_LT(MaxAbsDiff(RotationFromRpy(back), R), 1e-12);
    }
  }
}

TEST(RpyTest, SlightlyNonOrthonormalInputStaysFinite) {
  // |R20| a few ulps above 1 must not produce NaN (no asin of it).
  Mat3 R = Ry(kPi / 2) * Rx(0.3);
  R.row(2) *= 1.0 + 4e-16;
  const Vec3 rpy = RpyFromRotation(R);
  EXPECT_TRUE(rpy.allFinite());
  EXPECT_NEAR(rpy.y(), kPi / 2, 1e-7);
}

TEST(RpyTest, RateToLeftTangentMatchesNumericDerivative) {
  // R(rpy + d) R(rpy)^T ~= Exp(E d).
  std::mt19937_64 rng(35);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 rpy = RandomRpy(rng);
    const Mat3 R0 = RotationFromRpy(rpy);
    const auto numeric = NumericJacobian<3, 3>(
        rpy, [](const Vec3& a) { return RotationFromRpy(a); },
        [](const Vec3& a, const Vec3& d) -> Vec3 { return a + d; },
        [&](const Mat3& R, const Mat3&) { return LogSO3(R * R0.transpose()); });
    EXPECT_TRUE(JacobianNear(RpyRateToLeftTangent(rpy), numeric)) << rpy.transpose();
  }
}

TEST(RpyTest, LeftTangentToRateMatchesNumericDerivative) {
  // rpy(Exp(dphi) R) ~= rpy + E^-1 dphi, away from gimbal lock.
  std::mt19937_64 rng(36);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 rpy(Uniform(rng, -kPi, kPi), Uniform(rng, -1.4, 1.4), Uniform(rng, -kPi, kPi));
    const Mat3 R = RotationFromRpy(rpy);
    const auto numeric = NumericJacobian<3, 3>(
        R, [](const Mat3& M) { return RpyFromRotation(M); },
        [](const Mat3& M, const Vec3& d) -> Mat3 { return ExpSO3(d) * M; }, WrapRpyDiff);
    const Mat3 E_inv = LeftTangentToRpyRate(rpy);
    EXPECT_TRUE(JacobianNear(E_inv, numeric)) << rpy.transpose();
    EXPECT_LT(MaxAbsDiff(E_inv * RpyRateToLeftTangent(rpy), Mat3::Identity()), 1e-12);
  }
}

TEST(RpyTest, LeftTangentToRateRefusesGimbalLock) {
  EXPECT_THROW(LeftTangentToRpyRate(Vec3(0.1, kPi / 2, 0.2)), std::domain_error);
  EXPECT_THROW(LeftTangentToRpyRate(Vec3(0.1, -kPi / 2 + 1e-10, 0.2)), std::domain_error);
  // Close to, but not at, the singularity it still inverts E.
  const Vec3 rpy(0.1, kPi / 2 - 1e-6, 0.2);
  EXPECT_LT(MaxAbsDiff(LeftTangentToRpyRate(rpy) * RpyRateToLeftTangent(rpy), Mat3::Identity()),
            1e-8);
}

}  // namespace
}  // namespace camnet
