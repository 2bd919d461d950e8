// The floor chart (camnet/geometry/floor_chart.h): Plus and Minus invert each other, a turn about
// any vertical axis is a straight line through 0 at any angle (the property the chart is for),
// height and tilt are additive, and the first-order map from the box-plus tangent matches a
// central-difference Jacobian.

#include "camnet/geometry/floor_chart.h"

#include <gtest/gtest.h>

#include <random>

#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "geometry_test_util.h"

namespace camnet {
namespace {

using testing::JacobianNear;
using testing::kRandomPoints;
using testing::MaxAbsDiff;
using testing::NumericJacobian;
using testing::RandomPose3;
using testing::Uniform;

Vec6 RandomChartVector(std::mt19937_64& rng) {
  Vec6 zeta;
  zeta.head<3>() = testing::UniformVec3(rng, -3.0, 3.0);
  const Vec3 tilt = testing::RandomRotationVector(rng, 0.0, 1.5);
  zeta(3) = tilt.x();
  zeta(4) = tilt.y();
  zeta(5) = Uniform(rng, -3.0, 3.0);
  return zeta;
}

// A turn by `a` about the vertical axis through (px, py), computed without the chart.
Pose3 TurnAboutVerticalAxis(const Pose3& T, double px, double py, double a) {
  const Vec3 p(px, py, 0.0);
  const Mat3 Rz = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
  Pose3 out = Pose3::Identity();
  out.linear() = Rz * T.linear();
  out.translation() = Rz * (T.translation() - p) + p;
  return out;
}

TEST(FloorChartTest, MinusInvertsPlus) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T0 = RandomPose3(rng, 50.0);
    const Vec6 zeta = RandomChartVector(rng);
    EXPECT_LT(MaxAbsDiff(FloorChartMinus(FloorChartPlus(T0, zeta), T0), zeta), 1e-9) << i;
  }
}

TEST(FloorChartTest, PlusInvertsMinus) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T0 = RandomPose3(rng, 50.0);
    // Any T1 whose z axis is less than 180 deg from T0's: a box-plus step with angle < 2.5 rad.
    Vec6 xi;
    xi.head<3>() = testing::UniformVec3(rng, -20.0, 20.0);
    xi.tail<3>() = testing::RandomRotationVector(rng, 0.0, 2.5);
    const Pose3 T1 = BoxPlus(T0, xi);
    const Pose3 back = FloorChartPlus(T0, FloorChartMinus(T1, T0));
    EXPECT_LT(MaxAbsDiff(back.matrix(), T1.matrix()), 1e-9) << i;
  }
}

TEST(FloorChartTest, TurnAboutAVerticalAxisIsStraightAtAnyAngle) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T0 = RandomPose3(rng, 50.0);
    const double px = Uniform(rng, -40.0, 40.0);
    const double py = Uniform(rng, -40.0, 40.0);
    const double a = Uniform(rng, -2.0, 2.0);
    Vec6 expected;
    expected << a * py, -a * px, 0.0, 0.0, 0.0, a;
    const Vec6 zeta = FloorChartMinus(TurnAboutVerticalAxis(T0, px, py, a), T0);
    EXPECT_LT(MaxAbsDiff(zeta, expected), 1e-9) << i;
    // In the box-plus tangent the same turn is not linear in a: the chord bends.
    const Vec6 half = BoxMinus(TurnAboutVerticalAxis(T0, px, py, 0.5 * a), T0);
    const Vec6 full = BoxMinus(TurnAboutVerticalAxis(T0, px, py, a), T0);
    if (std::abs(a) > 0.5 && std::hypot(T0.translation().x() - px, T0.translation().y() - py) > 5) {
      EXPECT_GT((full.head<2>() - 2.0 * half.head<2>()).norm(), 1e-2) << i;
    }
  }
}

TEST(FloorChartTest, HeightAndTiltAreAdditive) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T0 = RandomPose3(rng, 50.0);
    const double dz = Uniform(rng, -2.0, 2.0);
    const Vec3 tilt(Uniform(rng, -0.8, 0.8), Uniform(rng, -0.8, 0.8), 0.0);
    Pose3 T1 = T0;
    T1.linear() = ExpSO3(tilt) * T0.linear();
    T1.translation().z() += dz;
    Vec6 expected;
    expected << 0.0, 0.0, dz, tilt.x(), tilt.y(), 0.0;
    EXPECT_LT(MaxAbsDiff(FloorChartMinus(T1, T0), expected), 1e-9) << i;
  }
}

TEST(FloorChartTest, FirstOrderMapFromBoxPlusMatchesNumericJacobian) {
  std::mt19937_64 rng(15);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T0 = RandomPose3(rng, 50.0);
    const auto f = [](const Pose3& T) { return T; };
    const auto plus = [](const Pose3& T, const Vec6& d) { return BoxPlus(T, d); };
    const auto minus = [](const Pose3& T1, const Pose3& T) { return FloorChartMinus(T1, T); };
    const Mat6 numeric = NumericJacobian<6, 6>(T0, f, plus, minus);
    EXPECT_TRUE(JacobianNear(FloorChartFromBoxPlus(T0), numeric, 1e-6)) << i;
    EXPECT_LT(MaxAbsDiff(FloorChartMinus(T0, T0), Vec6::Zero()), 1e-12);
  }
}

}  // namespace
}  // namespace camnet
