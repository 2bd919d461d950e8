// NearestPositiveDefinite against its definition: the result is symmetric with every eigenvalue
// >= ε, it is the nearest such matrix in the Frobenius norm (closed-form distance
// sqrt(Σ_{λ<ε} (ε-λ)²) for a symmetric input, and no random feasible matrix is nearer), and a
// matrix that is already positive definite above the floor comes back unchanged.

#include "camnet/io/nearest_positive_definite.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>

namespace camnet {
namespace {

Eigen::MatrixXd RandomOrthogonal(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = g(rng);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(m).householderQ();
}

// A symmetric matrix with the given eigenvalues in a random basis.
Eigen::MatrixXd WithEigenvalues(const Eigen::VectorXd& lambda, std::mt19937_64& rng) {
  const Eigen::MatrixXd q = RandomOrthogonal(static_cast<int>(lambda.size()), rng);
  const Eigen::MatrixXd a = q * lambda.asDiagonal() * q.transpose();
  return (a + a.transpose()) / 2;
}

double MinEigenvalue(const Eigen::MatrixXd& a) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues().minCoeff();
}

TEST(NearestPositiveDefinite, IndefiniteMatrixBecomesSymmetricPositiveDefiniteAtTheFloor) {
  std::mt19937_64 rng(7);
  Eigen::VectorXd lambda(6);
  lambda << 400.0, 250.0, 90.0, 10.0, -3.0, -0.5;
  const Eigen::MatrixXd a = WithEigenvalues(lambda, rng);
  const PositiveDefiniteRepair r = NearestPositiveDefinite(a, 1e-6);
  EXPECT_TRUE(r.changed);
  EXPECT_DOUBLE_EQ(r.floor, 1e-6 * 400.0);
  EXPECT_NEAR(r.min_eigenvalue, -3.0, 1e-9);
  EXPECT_EQ((r.matrix - r.matrix.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GE(MinEigenvalue(r.matrix), r.floor * (1 - 1e-6));
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(r.matrix).info(), Eigen::Success);
  // Only the two negative eigenvalues move, each up to the floor.
  const double expected = std::hypot(r.floor + 3.0, r.floor + 0.5);
  EXPECT_NEAR(r.frobenius_change, expected, 1e-9);
  EXPECT_NEAR((r.matrix - a).norm(), expected, 1e-9);
}

TEST(NearestPositiveDefinite, NoFeasibleMatrixIsNearer) {
  std::mt19937_64 rng(11);
  Eigen::VectorXd lambda(3);
  lambda << 5.0, 1.0, -2.0;
  const Eigen::MatrixXd a = WithEigenvalues(lambda, rng);
  const PositiveDefiniteRepair r = NearestPositiveDefinite(a, 1e-3);
  const double best = (r.matrix - a).norm();
  std::normal_distribution<double> g(0.0, 0.5);
  int feasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // A symmetric perturbation of the repair, projected onto the feasible set by lifting its
    // smallest eigenvalue when needed: a matrix with eigenvalues >= ε, not the repair.
    Eigen::MatrixXd d(3, 3);
    for (int i = 0; i < 9; ++i) d.data()[i] = g(rng);
    Eigen::MatrixXd x = r.matrix + (d + d.transpose()) / 2;
    const double lo = MinEigenvalue(x);
    if (lo < r.floor) x += (r.floor - lo) * Eigen::MatrixXd::Identity(3, 3);
    ++feasible;
    EXPECT_GE((x - a).norm(), best - 1e-12) << "trial " << trial;
  }
  EXPECT_EQ(feasible, 2000);
}

TEST(NearestPositiveDefinite, AsymmetricInputUsesItsSymmetricPart) {
  Eigen::MatrixXd a(2, 2);
  a << 2.0, 1.0, 3.0, 2.0;  // symmetric part [[2, 2], [2, 2]]: eigenvalues 4 and 0
  const PositiveDefiniteRepair r = NearestPositiveDefinite(a, 0.01);
  EXPECT_TRUE(r.changed);
  EXPECT_EQ(r.matrix(0, 1), r.matrix(1, 0));
  EXPECT_NEAR(MinEigenvalue(r.matrix), 0.04, 1e-12);
  // The change includes the dropped antisymmetric part [[0, -1], [1, 0]] / 2.
  const Eigen::MatrixXd sym = (a + a.transpose()) / 2;
  EXPECT_NEAR(r.frobenius_change * r.frobenius_change,
              (r.matrix - sym).squaredNorm() + (a - sym).squaredNorm(), 1e-12);
}

TEST(NearestPositiveDefinite, PositiveDefiniteInputIsReturnedUnchanged) {
  std::mt19937_64 rng(3);
  Eigen::VectorXd lambda(6);
  lambda << 1e4, 1e3, 50.0, 2.0, 1.0, 0.5;
  const Eigen::MatrixXd a = WithEigenvalues(lambda, rng);
  const PositiveDefiniteRepair r = NearestPositiveDefinite(a, 1e-6);
  EXPECT_FALSE(r.changed);
  EXPECT_EQ(r.frobenius_change, 0.0);
  EXPECT_TRUE(r.matrix == a);  // bit for bit
}

TEST(NearestPositiveDefinite, RefusesWhatItCannotRepair) {
  EXPECT_THROW(NearestPositiveDefinite(-Eigen::MatrixXd::Identity(3, 3), 1e-6),
               std::invalid_argument);
  EXPECT_THROW(NearestPositiveDefinite(Eigen::MatrixXd::Zero(3, 3), 1e-6), std::invalid_argument);
  EXPECT_THROW(NearestPositiveDefinite(Eigen::MatrixXd::Identity(2, 3), 1e-6),
               std::invalid_argument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(2, 2);
  nan(0, 1) = std::nan("");
  EXPECT_THROW(NearestPositiveDefinite(nan, 1e-6), std::invalid_argument);
  EXPECT_THROW(NearestPositiveDefinite(Eigen::MatrixXd::Identity(2, 2), 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace camnet
