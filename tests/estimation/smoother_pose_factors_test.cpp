// Specification of the pose factors (SE(2)/SE(3) relative pose, SE(2)/SE(3) priors):
//   - zero residual at a consistent state;
//   - ‖r‖² = eᵀΛe with a non-diagonal Λ, where e is computed independently with the geometry
//     module (Between, BoxMinus, Log) rather than with the factor's own templated code;
//   - Ceres' autodiff Jacobians, mapped to the tangent by the block manifolds, equal central
//     differences taken through camnet's BoxPlus, at the truth (zero error: the Log's
//     small-angle branch) and away from it.

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "camnet/estimation/smoother/pose2_between_factor.h"
#include "camnet/estimation/smoother/pose2_prior_factor.h"
#include "camnet/estimation/smoother/pose3_between_factor.h"
#include "camnet/estimation/smoother/pose3_prior_factor.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "smoother_test_util.h"

namespace camnet {
namespace {

using testing::Block;
using testing::ExpectJacobiansMatchNumeric;
using testing::kPi;
using testing::RandomPose2;
using testing::RandomPose3;
using testing::RandomSpd;
using testing::RandomTangent;
using testing::Residual;
using testing::Uniform;

constexpr int kPoseFactorTrials = 100;

Pose2 PerturbPose2(const Pose2& p, std::mt19937_64& rng, double t, double a) {
  return Pose2{p.x + Uniform(rng, -t, t), p.y + Uniform(rng, -t, t),
               WrapAngle(p.theta + Uniform(rng, -a, a))};
}

// ---- SE(2) relative pose ----------------------------------------------------------------

// e = (R(θ_i)ᵀ(t_j − t_i) − t̃, Wrap(θ_j − θ_i − θ̃)) from the geometry module.
Vec3 Pose2BetweenErrorReference(const Pose2& w_i, const Pose2& w_j, const Pose2& z) {
  const Pose2 i_j = Between(w_i, w_j);
  return Vec3(i_j.x - z.x, i_j.y - z.y, WrapAngle(i_j.theta - z.theta));
}

TEST(Pose2BetweenFactorTest, ZeroAtTheMeasuredRelativePose) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose2 w_i = RandomPose2(rng), w_j = RandomPose2(rng);
    const std::unique_ptr<ceres::CostFunction> cost(Pose2BetweenFactor::Create(
        Between(w_i, w_j), SqrtInformationFromInformation<3>(RandomSpd<3>(rng, 50.0))));
    EXPECT_LT(Residual(*cost, {Block::FromPose2(w_i), Block::FromPose2(w_j)}).norm(), 1e-12);
  }
}

TEST(Pose2BetweenFactorTest, SquaredResidualIsChi2WithNonDiagonalInformation) {
  std::mt19937_64 rng(22);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose2 w_i = RandomPose2(rng), w_j = RandomPose2(rng);
    const Pose2 z = PerturbPose2(Between(w_i, w_j), rng, 0.5, 1.0);
    const Mat3 information = RandomSpd<3>(rng, 50.0);
    const std::unique_ptr<ceres::CostFunction> cost(
        Pose2BetweenFactor::Create(z, SqrtInformationFromInformation<3>(information)));
    const Vec3 e = Pose2BetweenErrorReference(w_i, w_j, z);
    const double chi2 = e.dot(information * e);
    const Eigen::VectorXd r = Residual(*cost, {Block::FromPose2(w_i), Block::FromPose2(w_j)});
    EXPECT_NEAR(r.squaredNorm(), chi2, 1e-10 * (1.0 + chi2));
  }
}

TEST(Pose2BetweenFactorTest, JacobiansMatchNumericDifferences) {
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose2 w_i = RandomPose2(rng), w_j = RandomPose2(rng);
    // Half the trials at the truth, half with errors up to 1 rad.
    const double a = trial % 2 == 0 ? 0.0 : 1.0;
    const Pose2 z = PerturbPose2(Between(w_i, w_j), rng, a, a);
    const std::unique_ptr<ceres::CostFunction> cost(
        Pose2BetweenFactor::Create(z, SqrtInformationFromInformation<3>(RandomSpd<3>(rng, 50.0))));
    ExpectJacobiansMatchNumeric(*cost, {Block::FromPose2(w_i), Block::FromPose2(w_j)});
  }
}

TEST(Pose2BetweenFactorTest, HeadingErrorIsWrappedAcrossThePiSeam) {
  // θ_i = 3.1, θ_j = -3.1: the true turn is +0.083 rad, not -6.2.
  const Pose2 w_i{0, 0, 3.1}, w_j{0, 0, -3.1};
  const Pose2 z{0, 0, 2.0 * kPi - 6.2};
  const std::unique_ptr<ceres::CostFunction> cost(Pose2BetweenFactor::Create(z, Mat3::Identity()));
  EXPECT_LT(Residual(*cost, {Block::FromPose2(w_i), Block::FromPose2(w_j)}).norm(), 1e-12);
}

// ---- SE(3) relative pose ----------------------------------------------------------------

// e = (t, Log R) of T_err = z⁻¹ · T_w_i⁻¹ · T_w_j, from the geometry module.
Vec6 Pose3BetweenErrorReference(const Pose3& w_i, const Pose3& w_j, const Pose3& z) {
  const Pose3 err = Compose(Inverse(z), Between(w_i, w_j));
  Vec6 e;
  e << err.translation(), LogSO3(err.linear());
  return e;
}

TEST(Pose3BetweenFactorTest, ZeroAtTheMeasuredRelativePose) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose3 w_i = RandomPose3(rng), w_j = RandomPose3(rng);
    const std::unique_ptr<ceres::CostFunction> cost(Pose3BetweenFactor::Create(
        Between(w_i, w_j), SqrtInformationFromInformation<6>(RandomSpd<6>(rng, 50.0))));
    EXPECT_LT(Residual(*cost, {Block::FromPose3(w_i), Block::FromPose3(w_j)}).norm(), 1e-10);
  }
}

TEST(Pose3BetweenFactorTest, SquaredResidualIsChi2WithNonDiagonalInformation) {
  std::mt19937_64 rng(32);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose3 w_i = RandomPose3(rng), w_j = RandomPose3(rng);
    // Errors up to 2.5 rad: the Log is exact well past where 2·vec(q) would flatten out.
    const Pose3 z = BoxPlus(Between(w_i, w_j), RandomTangent(rng, 1.0, 2.5));
    const Mat6 information = RandomSpd<6>(rng, 50.0);
    const std::unique_ptr<ceres::CostFunction> cost(
        Pose3BetweenFactor::Create(z, SqrtInformationFromInformation<6>(information)));
    const Vec6 e = Pose3BetweenErrorReference(w_i, w_j, z);
    const double chi2 = e.dot(information * e);
    const Eigen::VectorXd r = Residual(*cost, {Block::FromPose3(w_i), Block::FromPose3(w_j)});
    EXPECT_NEAR(r.squaredNorm(), chi2, 1e-9 * (1.0 + chi2));
  }
}

TEST(Pose3BetweenFactorTest, RotationErrorIsTwiceG2oQuaternionVectorForSmallErrors) {
  // g2o's error is (t_err, vec(q_err)); this factor's rotation part is Log(q_err), which is
  // 2·vec(q_err) to first order (docs: the factor-½ conversion of g2o information).
  std::mt19937_64 rng(33);
  const Pose3 w_i = RandomPose3(rng), w_j = RandomPose3(rng);
  Vec6 xi = Vec6::Zero();
  xi.tail<3>() = Vec3(1e-3, -2e-3, 0.5e-3);
  const Pose3 z = BoxPlus(Between(w_i, w_j), xi);
  const Pose3 err = Compose(Inverse(z), Between(w_i, w_j));
  Eigen::Quaterniond q_err(err.linear());
  if (q_err.w() < 0) q_err.coeffs() = -q_err.coeffs();
  const Vec6 e = Pose3BetweenErrorReference(w_i, w_j, z);
  // θ − 2 sin(θ/2) = θ³/24 + ...: they differ only at third order.
  const double angle = e.tail<3>().norm();
  EXPECT_LT((e.tail<3>() - 2.0 * q_err.vec()).norm(), angle * angle * angle / 20.0);
}

TEST(Pose3BetweenFactorTest, JacobiansMatchNumericDifferences) {
  std::mt19937_64 rng(34);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose3 w_i = RandomPose3(rng), w_j = RandomPose3(rng);
    const Pose3 z = trial % 2 == 0 ? Between(w_i, w_j)
                                   : BoxPlus(Between(w_i, w_j), RandomTangent(rng, 1.0, 2.0));
    const std::unique_ptr<ceres::CostFunction> cost(
        Pose3BetweenFactor::Create(z, SqrtInformationFromInformation<6>(RandomSpd<6>(rng, 50.0))));
    ExpectJacobiansMatchNumeric(*cost, {Block::FromPose3(w_i), Block::FromPose3(w_j)});
  }
}

// ---- Priors -----------------------------------------------------------------------------

TEST(Pose2PriorFactorTest, SquaredResidualIsChi2AndJacobiansMatch) {
  std::mt19937_64 rng(41);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose2 mean = RandomPose2(rng);
    const Pose2 pose = PerturbPose2(mean, rng, 1.0, 1.0);
    const Mat3 covariance = RandomSpd<3>(rng, 0.01);
    const std::unique_ptr<ceres::CostFunction> cost(
        Pose2PriorFactor::Create(mean, SqrtInformationFromCovariance<3>(covariance)));
    const Vec3 e(pose.x - mean.x, pose.y - mean.y, WrapAngle(pose.theta - mean.theta));
    const double chi2 = e.dot(covariance.inverse() * e);
    EXPECT_NEAR(Residual(*cost, {Block::FromPose2(pose)}).squaredNorm(), chi2, 1e-9 * (1.0 + chi2));
    ExpectJacobiansMatchNumeric(*cost, {Block::FromPose2(pose)});
  }
}

TEST(Pose3PriorFactorTest, ErrorIsTheBoxPlusTangentOfTheMean) {
  // At T = T̄ ⊞ ξ the error is ξ, so the prior's covariance is in the manifold's tangent.
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose3 mean = RandomPose3(rng);
    const Vec6 xi = RandomTangent(rng, 1.0, 2.5);
    const Mat6 covariance = RandomSpd<6>(rng, 0.01);
    const Mat6 U = SqrtInformationFromCovariance<6>(covariance);
    const std::unique_ptr<ceres::CostFunction> cost(Pose3PriorFactor::Create(mean, U));
    const Eigen::VectorXd r = Residual(*cost, {Block::FromPose3(BoxPlus(mean, xi))});
    EXPECT_LT((r - U * xi).norm(), 1e-9 * (1.0 + r.norm()));
    const double chi2 = xi.dot(covariance.inverse() * xi);
    EXPECT_NEAR(r.squaredNorm(), chi2, 1e-8 * (1.0 + chi2));
  }
}

TEST(Pose3PriorFactorTest, JacobiansMatchNumericDifferences) {
  std::mt19937_64 rng(43);
  for (int trial = 0; trial < kPoseFactorTrials; ++trial) {
    const Pose3 mean = RandomPose3(rng);
    const Pose3 pose = trial % 2 == 0 ? mean : BoxPlus(mean, RandomTangent(rng, 1.0, 2.0));
    const std::unique_ptr<ceres::CostFunction> cost(
        Pose3PriorFactor::Create(mean, SqrtInformationFromCovariance<6>(RandomSpd<6>(rng, 0.01))));
    ExpectJacobiansMatchNumeric(*cost, {Block::FromPose3(pose)});
  }
}

}  // namespace
}  // namespace camnet
