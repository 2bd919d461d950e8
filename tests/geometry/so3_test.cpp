// Specification of the SO(3) helpers: Hat/Vee, Exp/Log (including their
// accuracy near 0 and near pi) and the left/right Jacobians.

#include "camnet/geometry/so3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry_test_util.h"

namespace camnet {
namespace {

using testing::JacobianNear;
using testing::kPi;
using testing::kRandomPoints;
using testing::MaxAbsDiff;
using testing::NumericJacobian;
using testing::RandomRotationVector;

TEST(So3Test, HatIsTheCrossProductAndVeeUndoesIt) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 a = testing::UniformVec3(rng, -3, 3);
    const Vec3 b = testing::UniformVec3(rng, -3, 3);
    EXPECT_LT(MaxAbsDiff(Hat(a) * b, a.cross(b)), 1e-14);
    EXPECT_EQ(Hat(a).transpose(), Mat3(-Hat(a)));
    EXPECT_LT(MaxAbsDiff(Vee(Hat(a)), a), 1e-15);
  }
}

TEST(So3Test, ExpMatchesEigenAngleAxis) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 w = RandomRotationVector(rng, 0.0, kPi);
    const Mat3 expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    const Mat3 R = ExpSO3(w);
    EXPECT_LT(MaxAbsDiff(R, expected), 1e-14);
    EXPECT_LT(MaxAbsDiff(R * R.transpose(), Mat3::Identity()), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
}

TEST(So3Test, ExpOfZeroIsIdentityAndLogOfIdentityIsZero) {
  EXPECT_EQ(ExpSO3(Vec3::Zero()), Mat3::Identity());
  EXPECT_EQ(LogSO3(Mat3::Identity()), Vec3::Zero());
}

TEST(So3Test, ExpOfTinyAngleIsFirstOrderRotation) {
  // For |w| = 1e-12 the second-order term is 1e-24: R = I + Hat(w) to round-off.
  const Vec3 w(3e-13, -4e-13, 12e-13 / 1.3);
  EXPECT_LT(MaxAbsDiff(ExpSO3(w), Mat3::Identity() + Hat(w)), 1e-20);
}

TEST(So3Test, LogInvertsExpAtRandomAngles) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 w = RandomRotationVector(rng, 0.0, kPi - 1e-6);
    EXPECT_LT(MaxAbsDiff(LogSO3(ExpSO3(w)), w), 1e-12) << w.transpose();
  }
}

// Angles where naive formulas fail: acos of the trace loses all digits near 0
// and near pi, and sin(theta) -> 0 at both ends.
class So3EdgeAngleTest : public ::testing::TestWithParam<double> {};

TEST_P(So3EdgeAngleTest, LogExpRoundTripWithin1e9) {
  const double angle = GetParam();
  std::mt19937_64 rng(4);
  for (int i = 0; i < 50; ++i) {
    const Vec3 w = RandomRotationVector(rng, angle, angle);
    const Vec3 w_back = LogSO3(ExpSO3(w));
    EXPECT_LT(MaxAbsDiff(w_back, w), 1e-9) << "angle " << angle;
    // Relative accuracy matters near 0: the direction must survive.
    EXPECT_LT((w_back - w).norm(), 1e-9 * angle) << "angle " << angle;
  }
}

TEST_P(So3EdgeAngleTest, ExpLogRoundTripOfIndependentRotation) {
  const double angle = GetParam();
  std::mt19937_64 rng(5);
  for (int i = 0; i < 50; ++i) {
    const Vec3 axis = RandomRotationVector(rng, 1.0, 1.0);
    const Mat3 R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const Vec3 w = LogSO3(R);
    EXPECT_NEAR(w.norm(), angle, 1e-9 * std::max(angle, 1e-3));
    EXPECT_LT(MaxAbsDiff(ExpSO3(w), R), 1e-14);
  }
}

INSTANTIATE_TEST_SUITE_P(NearZeroAndPi, So3EdgeAngleTest,
                         ::testing::Values(1e-12, 1e-8, 1e-4, 1e-3, 2e-3, 1.0, kPi - 1e-6,
                                           kPi - 1e-9));

TEST(So3Test, LogAtExactlyPiGivesAnAngleOfPiAlongTheAxis) {
  std::mt19937_64 rng(6);
  for (int i = 0; i < 50; ++i) {
    const Vec3 axis = RandomRotationVector(rng, 1.0, 1.0);
    const Mat3 R = ExpSO3(kPi * axis);
    const Vec3 w = LogSO3(R);
    EXPECT_NEAR(w.norm(), kPi, 1e-12);
    // Either sign of the axis is the same rotation at pi.
    EXPECT_LT(std::min((w - kPi * axis).norm(), (w + kPi * axis).norm()), 1e-9);
    EXPECT_LT(MaxAbsDiff(ExpSO3(w), R), 1e-14);
  }
}

TEST(So3Test, LogNeverExceedsPi) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Mat3 R = testing::RandomRotation(rng);
    const Vec3 w = LogSO3(R);
    EXPECT_LE(w.norm(), kPi + 1e-15);
    EXPECT_LT(MaxAbsDiff(ExpSO3(w), R), 1e-14);
  }
}

// Perturbations and differences on SO(3), written out in the tests so the
// definition of each Jacobian is visible here.
Vec3 AddVec(const Vec3& w, const Vec3& d) { return w + d; }

TEST(So3Test, LeftJacobianMatchesNumericDerivative) {
  // Exp(w + d) Exp(w)^T ~= Exp(J_l(w) d).
  std::mt19937_64 rng(8);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 w = RandomRotationVector(rng, i < 20 ? 1e-6 : 0.0, i < 20 ? 1e-2 : kPi - 0.1);
    const Mat3 R0 = ExpSO3(w);
    const auto numeric = NumericJacobian<3, 3>(
        w, [](const Vec3& v) { return ExpSO3(v); }, AddVec,
        [&](const Mat3& R, const Mat3&) { return LogSO3(R * R0.transpose()); });
    EXPECT_TRUE(JacobianNear(LeftJacobianSO3(w), numeric)) << w.transpose();
  }
}

TEST(So3Test, RightJacobianMatchesNumericDerivative) {
  // Exp(w)^T Exp(w + d) ~= Exp(J_r(w) d).
  std::mt19937_64 rng(9);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 w = RandomRotationVector(rng, i < 20 ? 1e-6 : 0.0, i < 20 ? 1e-2 : kPi - 0.1);
    const Mat3 R0 = ExpSO3(w);
    const auto numeric = NumericJacobian<3, 3>(
        w, [](const Vec3& v) { return ExpSO3(v); }, AddVec,
        [&](const Mat3& R, const Mat3&) { return LogSO3(R0.transpose() * R); });
    EXPECT_TRUE(JacobianNear(RightJacobianSO3(w), numeric)) << w.transpose();
  }
}

TEST(So3Test, LeftJacobianInverseMatchesNumericDerivativeOfLog) {
  // Log(Exp(d) R) ~= Log(R) + J_l^-1(Log R) d.
  std::mt19937_64 rng(10);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 w = RandomRotationVector(rng, i < 20 ? 1e-6 : 0.0, i < 20 ? 1e-2 : kPi - 0.1);
    const Mat3 R = ExpSO3(w);
    const auto numeric = NumericJacobian<3, 3>(
        R, [](const Mat3& M) { return LogSO3(M); },
        [](const Mat3& M, const Vec3& d) -> Mat3 { return ExpSO3(d) * M; },
        [](const Vec3& a, const Vec3& b) -> Vec3 { return a - b; });
    EXPECT_TRUE(JacobianNear(LeftJacobianInvSO3(w), numeric)) << w.transpose();
    EXPECT_LT(MaxAbsDiff(LeftJacobianInvSO3(w) * LeftJacobianSO3(w), Mat3::Identity()), 1e-12);
  }
}

TEST(So3Test, RightJacobianInverseMatchesNumericDerivativeOfLog) {
  // Log(R Exp(d)) ~= Log(R) + J_r^-1(Log R) d.
  std::mt19937_64 rng(11);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3 w = RandomRotationVector(rng, i < 20 ? 1e-6 : 0.0, i < 20 ? 1e-2 : kPi - 0.1);
    const Mat3 R = ExpSO3(w);
    const auto numeric = NumericJacobian<3, 3>(
        R, [](const Mat3& M) { return LogSO3(M); },
        [](const Mat3& M, const Vec3& d) -> Mat3 { return M * ExpSO3(d); },
        [](const Vec3& a, const Vec3& b) -> Vec3 { return a - b; });
    EXPECT_TRUE(JacobianNear(RightJacobianInvSO3(w), numeric)) << w.transpose();
    EXPECT_LT(MaxAbsDiff(RightJacobianInvSO3(w) * RightJacobianSO3(w), Mat3::Identity()), 1e-12);
  }
}

TEST(So3Test, JacobiansAreContinuousAcrossTheSeriesThreshold) {
  // The closed forms and the Taylor series must agree where one hands over to
  // the other; a jump would show up as a kink in every optimizer using them.
  // The two points are 2e-15 rad apart, so any difference above ~1e-15 is a jump.
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  const Vec3 below = (1e-3 * (1.0 - 1e-12)) * axis;
  const Vec3 above = (1e-3 * (1.0 + 1e-12)) * axis;
  EXPECT_LT(MaxAbsDiff(LeftJacobianSO3(below), LeftJacobianSO3(above)), 1e-14);
  EXPECT_LT(MaxAbsDiff(LeftJacobianInvSO3(below), LeftJacobianInvSO3(above)), 1e-14);
  EXPECT_LT(MaxAbsDiff(ExpSO3(below), ExpSO3(above)), 1e-14);
  const Vec3 log_below = LogSO3(Eigen::AngleAxisd(below.norm(), axis).toRotationMatrix());
  const Vec3 log_above = LogSO3(Eigen::AngleAxisd(above.norm(), axis).toRotationMatrix());
  EXPECT_LT(MaxAbsDiff(log_below, below), 1e-17);
  EXPECT_LT(MaxAbsDiff(log_above, above), 1e-17);
}

TEST(So3Test, LeftJacobianInverseIsFiniteAtPi) {
  const Vec3 w = kPi * Vec3(0.0, 0.6, 0.8);
  const Mat3 J_inv = LeftJacobianInvSO3(w);
  EXPECT_TRUE(J_inv.allFinite());
  EXPECT_LT(MaxAbsDiff(J_inv * LeftJacobianSO3(w), Mat3::Identity()), 1e-12);
}

}  // namespace
}  // namespace camnet
