// Specification of camnet's SE(3) perturbation convention
//   T [+] (dt, dphi) = (t + dt, Exp(dphi) R)
// (and how it relates to Ceres' ProductManifold<EuclideanManifold<3>,
// EigenQuaternionManifold>), of [+]/[-] consistency, and of every SE(3)
// Jacobian against central differences taken through that same [+]/[-].

#include "camnet/geometry/pose3.h"

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <gtest/gtest.h>

#include <random>

#include "camnet/geometry/rpy.h"
#include "camnet/geometry/so3.h"
#include "geometry_test_util.h"

namespace camnet {
namespace {

using testing::JacobianNear;
using testing::kPi;
using testing::kRandomPoints;
using testing::MaxAbsDiff;
using testing::NumericJacobian;
using testing::RandomPose3;
using testing::Uniform;

Vec6 RandomTangent(std::mt19937_64& rng, double max_angle) {
  Vec6 xi;
  xi.head<3>() = testing::UniformVec3(rng, -2, 2);
  xi.tail<3>() = testing::RandomRotationVector(rng, 0.0, max_angle);
  return xi;
}

Pose3 Plus(const Pose3& T, const Vec6& xi) { return BoxPlus(T, xi); }
Vec6 Minus(const Pose3& T1, const Pose3& T0) { return BoxMinus(T1, T0); }

TEST(Pose3Test, BoxPlusIsCeresProductManifoldWithHalfAngleRotationTangent) {
  // Ceres' quaternion Plus is [cos|d|, sin|d| d/|d|] * q: a LEFT perturbation,
  // like ours, but its tangent d is HALF the rotation vector (the rotation is
  // Exp(2 d)). So (dt, dphi) in camnet is (dt, dphi / 2) in Ceres, and a Ceres
  // tangent-space covariance must be scaled by diag(1,1,1,2,2,2) on both sides.
  // Layout of the Ceres parameter block: (x, y, z, qx, qy, qz, qw).
  const ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>
      manifold;
  ASSERT_EQ(manifold.AmbientSize(), 7);
  ASSERT_EQ(manifold.TangentSize(), 6);
  Vec6 camnet_from_ceres;
  camnet_from_ceres << 1, 1, 1, 2, 2, 2;
  std::mt19937_64 rng(40);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T = RandomPose3(rng);
    const Vec6 xi = RandomTangent(rng, kPi - 0.01);
    const Vec6 xi_ceres = xi.cwiseQuotient(camnet_from_ceres);
    const Eigen::Quaterniond q(T.linear());
    Eigen::Matrix<double, 7, 1> x;
    x << T.translation(), q.coeffs();
    Eigen::Matrix<double, 7, 1> x_plus;
    ASSERT_TRUE(manifold.Plus(x.data(), xi_ceres.data(), x_plus.data()));
    const Eigen::Quaterniond q_plus(x_plus.tail<4>());

    const Pose3 T_plus = BoxPlus(T, xi);
    EXPECT_LT(MaxAbsDiff(T_plus.translation(), x_plus.head<3>()), 1e-14);
    EXPECT_LT(MaxAbsDiff(T_plus.linear(), q_plus.toRotationMatrix()), 1e-14);

    Vec6 minus_ceres;
    ASSERT_TRUE(manifold.Minus(x_plus.data(), x.data(), minus_ceres.data()));
    EXPECT_LT(MaxAbsDiff(BoxMinus(T_plus, T), minus_ceres.cwiseProduct(camnet_from_ceres)), 1e-10);
  }
}

TEST(Pose3Test, CeresTangentCovarianceConvertsThroughTheManifoldJacobian) {
  // Sigma = J Sigma_ceres J^T with J = d BoxMinus(CeresPlus(x, d), x) / d d at 0.
  const ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>
      manifold;
  std::mt19937_64 rng(50);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T = RandomPose3(rng);
    Eigen::Matrix<double, 7, 1> x;
    x << T.translation(), Eigen::Quaterniond(T.linear()).coeffs();
    const auto ceres_plus = [&](const Eigen::Matrix<double, 7, 1>& block, const Vec6& d) {
      Eigen::Matrix<double, 7, 1> out;
      manifold.Plus(block.data(), d.data(), out.data());
      return out;
    };
    const auto to_pose = [](const Eigen::Matrix<double, 7, 1>& block) {
      Pose3 P = Pose3::Identity();
      P.translation() = block.head<3>();
      P.linear() = Eigen::Quaterniond(block.tail<4>()).normalized().toRotationMatrix();
      return P;
    };
    const auto J = NumericJacobian<6, 6>(x, to_pose, ceres_plus, Minus);
    Mat6 A;
    for (int k = 0; k < 36; ++k) A(k) = Uniform(rng, -1, 1);
    const Mat6 cov_ceres = A * A.transpose() + Mat6::Identity();
    EXPECT_TRUE(JacobianNear(CovarianceFromCeresTangent(cov_ceres), J * cov_ceres * J.transpose()));
    const Vec6 d = A.col(0);
    EXPECT_TRUE(JacobianNear(TangentFromCeresTangent(d), J * d));
  }
}

TEST(Pose3Test, BoxPlusRotatesInTheWorldFrame) {
  // A left perturbation about world z turns the body x axis about world z,
  // whatever the body orientation; the translation is not rotated.
  Pose3 T = Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();
  T.translation() = Vec3(1, 2, 3);
  Vec6 xi = Vec6::Zero();
  xi(5) = kPi / 2;
  const Pose3 T_plus = BoxPlus(T, xi);
  EXPECT_LT(MaxAbsDiff(T_plus.linear() * Vec3::UnitX(), Vec3::UnitY()), 1e-15);
  EXPECT_EQ(T_plus.translation(), Vec3(1, 2, 3));
}

TEST(Pose3Test, BoxMinusInvertsBoxPlus) {
  std::mt19937_64 rng(41);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T = RandomPose3(rng);
    const Vec6 xi = RandomTangent(rng, kPi - 1e-6);
    EXPECT_LT(MaxAbsDiff(BoxMinus(BoxPlus(T, xi), T), xi), 1e-12);
    const Pose3 T1 = RandomPose3(rng);
    EXPECT_LT(MaxAbsDiff(BoxPlus(T, BoxMinus(T1, T)).matrix(), T1.matrix()), 1e-13);
  }
  const Pose3 T = RandomPose3(rng);
  EXPECT_LT(BoxMinus(T, T).norm(), 1e-15);
}

TEST(Pose3Test, ComposeInverseAndBetweenAreRigidTransformAlgebra) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T_a_b = RandomPose3(rng);
    const Pose3 T_b_c = RandomPose3(rng);
    const Vec3 p_c = testing::UniformVec3(rng, -3, 3);
    // T_a_c maps c coordinates to a: the same as going through b.
    EXPECT_LT(MaxAbsDiff(Compose(T_a_b, T_b_c) * p_c, T_a_b * (T_b_c * p_c)), 1e-13);
    EXPECT_LT(MaxAbsDiff(Compose(T_a_b, T_b_c).matrix(), T_a_b.matrix() * T_b_c.matrix()), 1e-13);
    EXPECT_LT(MaxAbsDiff((Inverse(T_a_b) * T_a_b).matrix(), Eigen::Matrix4d::Identity()), 1e-14);
    EXPECT_LT(MaxAbsDiff(Inverse(T_a_b).matrix(), T_a_b.matrix().inverse()), 1e-13);
    EXPECT_LT(MaxAbsDiff(Between(T_a_b, T_b_c).matrix(), (Inverse(T_a_b) * T_b_c).matrix()), 1e-13);
  }
}

TEST(Pose3Test, ComposeJacobiansMatchNumericDerivatives) {
  std::mt19937_64 rng(43);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T_a_b = RandomPose3(rng);
    const Pose3 T_b_c = RandomPose3(rng);
    const auto num_left = NumericJacobian<6, 6>(
        T_a_b, [&](const Pose3& T) { return Compose(T, T_b_c); }, Plus, Minus);
    const auto num_right = NumericJacobian<6, 6>(
        T_b_c, [&](const Pose3& T) { return Compose(T_a_b, T); }, Plus, Minus);
    EXPECT_TRUE(JacobianNear(ComposeJacobianLeft(T_a_b, T_b_c), num_left));
    EXPECT_TRUE(JacobianNear(ComposeJacobianRight(T_a_b, T_b_c), num_right));
  }
}

TEST(Pose3Test, InverseJacobianMatchesNumericDerivative) {
  std::mt19937_64 rng(44);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T = RandomPose3(rng);
    const auto numeric = NumericJacobian<6, 6>(
        T, [](const Pose3& X) { return Inverse(X); }, Plus, Minus);
    EXPECT_TRUE(JacobianNear(InverseJacobian(T), numeric));
  }
}

TEST(Pose3Test, BetweenJacobiansMatchNumericDerivatives) {
  std::mt19937_64 rng(45);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T_w_a = RandomPose3(rng);
    const Pose3 T_w_b = RandomPose3(rng);
    const auto num_first = NumericJacobian<6, 6>(
        T_w_a, [&](const Pose3& T) { return Between(T, T_w_b); }, Plus, Minus);
    const auto num_second = NumericJacobian<6, 6>(
        T_w_b, [&](const Pose3& T) { return Between(T_w_a, T); }, Plus, Minus);
    EXPECT_TRUE(JacobianNear(BetweenJacobianFirst(T_w_a, T_w_b), num_first));
    EXPECT_TRUE(JacobianNear(BetweenJacobianSecond(T_w_a, T_w_b), num_second));
  }
}

TEST(Pose3Test, XyzRpyRoundTrip) {
  std::mt19937_64 rng(46);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Pose3 T = RandomPose3(rng);
    const Vec6 v = ToXyzRpy(T);
    EXPECT_EQ(v.head<3>(), T.translation());
    EXPECT_LT(MaxAbsDiff(FromXyzRpy(v).matrix(), T.matrix()), 1e-14);
  }
}

TEST(Pose3Test, XyzRpyToTangentMatchesNumericDerivative) {
  // BoxMinus(FromXyzRpy(v + d), FromXyzRpy(v)) ~= J d.
  std::mt19937_64 rng(47);
  for (int i = 0; i < kRandomPoints; ++i) {
    Vec6 v;
    v << testing::UniformVec3(rng, -5, 5), Uniform(rng, -kPi, kPi), Uniform(rng, -1.5, 1.5),
        Uniform(rng, -kPi, kPi);
    const auto numeric = NumericJacobian<6, 6>(
        v, [](const Vec6& p) { return FromXyzRpy(p); },
        [](const Vec6& p, const Vec6& d) -> Vec6 { return p + d; }, Minus);
    EXPECT_TRUE(JacobianNear(XyzRpyToTangent(v), numeric));
  }
}

TEST(Pose3Test, TangentToXyzRpyMatchesNumericDerivative) {
  // ToXyzRpy(T [+] xi) ~= ToXyzRpy(T) + J xi (angles differenced with wrapping).
  std::mt19937_64 rng(48);
  for (int i = 0; i < kRandomPoints; ++i) {
    Vec6 v;
    v << testing::UniformVec3(rng, -5, 5), Uniform(rng, -kPi, kPi), Uniform(rng, -1.4, 1.4),
        Uniform(rng, -kPi, kPi);
    const Pose3 T = FromXyzRpy(v);
    const auto numeric = NumericJacobian<6, 6>(
        T, [](const Pose3& X) { return ToXyzRpy(X); }, Plus,
        [](const Vec6& a, const Vec6& b) -> Vec6 {
          Vec6 d = a - b;
          for (int k = 3; k < 6; ++k) d(k) = std::remainder(d(k), 2.0 * kPi);
          return d;
        });
    const Mat6 J = TangentToXyzRpy(v);
    EXPECT_TRUE(JacobianNear(J, numeric));
    EXPECT_LT(MaxAbsDiff(J * XyzRpyToTangent(v), Mat6::Identity()), 1e-12);
  }
}

TEST(Pose3Test, TangentToXyzRpyRefusesGimbalLock) {
  Vec6 v;
  v << 1, 2, 3, 0.1, -kPi / 2, 0.3;
  EXPECT_THROW(TangentToXyzRpy(v), std::domain_error);
}

TEST(Pose3Test, CovariancePropagatesLikeSamples) {
  // The point of one convention: a covariance in the [+] tangent pushed through
  // ComposeJacobianLeft matches the spread of sampled, composed poses.
  std::mt19937_64 rng(49);
  const Pose3 T_w_cam = RandomPose3(rng);
  const Pose3 T_cam_robot = RandomPose3(rng, 2.0);
  Vec6 sigma;
  sigma << 0.01, 0.02, 0.015, 0.002, 0.003, 0.001;
  const Mat6 cov = sigma.cwiseAbs2().asDiagonal();
  const Mat6 J = ComposeJacobianLeft(T_w_cam, T_cam_robot);
  const Mat6 cov_expected = J * cov * J.transpose();

  const Pose3 T_w_robot = Compose(T_w_cam, T_cam_robot);
  std::normal_distribution<double> n(0.0, 1.0);
  constexpr int kSamples = 20000;
  Mat6 cov_sampled = Mat6::Zero();
  for (int s = 0; s < kSamples; ++s) {
    Vec6 xi;
    for (int k = 0; k < 6; ++k) xi(k) = sigma(k) * n(rng);
    const Vec6 e = BoxMinus(Compose(BoxPlus(T_w_cam, xi), T_cam_robot), T_w_robot);
    cov_sampled += e * e.transpose() / kSamples;
  }
  // Sampling error of a variance with 20000 samples is ~1% (sqrt(2/N)); allow 5%.
  const double scale = cov_expected.diagonal().maxCoeff();
  EXPECT_LT(MaxAbsDiff(cov_sampled, cov_expected), 0.05 * scale);
}

}  // namespace
}  // namespace camnet
