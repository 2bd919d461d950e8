// Specification of the one whitening rule of the smoother's factors: r = U e with UᵀU = Λ, so
// that ‖r‖² = eᵀΛe for any (non-diagonal) information, and why the lower factor is wrong.

#include "camnet/estimation/smoother/sqrt_information.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

#include "smoother_test_util.h"

namespace camnet {
namespace {

using testing::RandomSpd;

TEST(SqrtInformationTest, IsUpperTriangularAndSquaresToTheInformation) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat6 information = RandomSpd<6>(rng, 100.0);
    const Mat6 U = SqrtInformationFromInformation<6>(information);
    EXPECT_TRUE(U.isUpperTriangular(0.0));
    EXPECT_LT((U.transpose() * U - information).norm(), 1e-12 * information.norm());
  }
}

TEST(SqrtInformationTest, FromCovarianceWhitensTheCovariance) {
  // U Σ Uᵀ = I: the whitened error has identity covariance.
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat6 covariance = RandomSpd<6>(rng, 1e-3);
    const Mat6 U = SqrtInformationFromCovariance<6>(covariance);
    EXPECT_TRUE(U.isUpperTriangular(0.0));
    EXPECT_LT((U * covariance * U.transpose() - Mat6::Identity()).norm(), 1e-9);
  }
}

TEST(SqrtInformationTest, WhitenedSquaredNormIsTheMahalanobisDistance) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat3 information = RandomSpd<3>(rng, 10.0);
    const Mat3 U = SqrtInformationFromInformation<3>(information);
    const Vec3 e(testing::Uniform(rng, -1, 1), testing::Uniform(rng, -1, 1),
                 testing::Uniform(rng, -1, 1));
    Vec3 r;
    Whiten<3>(U, e.data(), r.data());
    const double chi2 = e.dot(information * e);
    EXPECT_NEAR(r.squaredNorm(), chi2, 1e-12 * (1.0 + chi2));
  }
}

TEST(SqrtInformationTest, LowerCholeskyFactorWeightsByTheWrongMatrix) {
  // Ceres' pose_graph examples whiten with L (Λ = L Lᵀ); r = L e gives ‖r‖² = eᵀLᵀLe, and
  // LᵀL ≠ Λ as soon as Λ has off-diagonal terms.
  Mat3 information;
  information << 4.0, 1.5, 0.5,  //
      1.5, 3.0, -1.0,            //
      0.5, -1.0, 2.0;
  const Mat3 L = Eigen::LLT<Mat3>(information).matrixL();
  const Mat3 U = SqrtInformationFromInformation<3>(information);
  EXPECT_LT((U.transpose() * U - information).norm(), 1e-12);
  EXPECT_GT((L.transpose() * L - information).norm(), 0.5);
}

TEST(SqrtInformationTest, RejectsMatricesThatAreNotAnInformation) {
  Mat3 asymmetric = Mat3::Identity();
  asymmetric(0, 1) = 0.5;
  EXPECT_THROW(SqrtInformationFromInformation<3>(asymmetric), std::invalid_argument);

  Mat3 indefinite = Mat3::Identity();
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(SqrtInformationFromInformation<3>(indefinite), std::invalid_argument);
  EXPECT_THROW(SqrtInformationFromCovariance<3>(indefinite), std::invalid_argument);
  EXPECT_THROW(SqrtInformationFromCovariance<3>(Mat3::Zero()), std::invalid_argument);

  Mat3 nan = Mat3::Identity();
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SqrtInformationFromInformation<3>(nan), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
