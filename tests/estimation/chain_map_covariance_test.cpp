// ChainMapCovariance against the dense inverse of the same information matrix.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>
#include <vector>

#include "camnet/estimation/smoother/chain_map_covariance.h"

namespace camnet {
namespace {

// A random positive definite information matrix with the chain + map structure: n blocks of
// size k coupled to their neighbours (J_i^T J_i of random "odometry" residuals between
// consecutive blocks and a random residual of each block alone), every third block coupled to
// a few of the m map columns ("observations").
Eigen::MatrixXd RandomChainMapInformation(int k, int n, int m, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const int N = k * n + m;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(N, N);
  const auto add = [&](const std::vector<int>& columns, int rows) {
    Eigen::MatrixXd J(rows, columns.size());
    for (int r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < columns.size(); ++c) J(r, c) = g(rng);
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    for (std::size_t a = 0; a < columns.size(); ++a)
      for (std::size_t b = 0; b < columns.size(); ++b) F(columns[a], columns[b]) += JtJ(a, b);
  };
  for (int i = 0; i < n; ++i) {
    std::vector<int> own;
    for (int c = 0; c < k; ++c) own.push_back(k * i + c);
    add(own, k);  // what block i sees on its own (a prior on the first, corners on the others)
    if (i > 0) {
      std::vector<int> pair = own;
      for (int c = 0; c < k; ++c) pair.push_back(k * (i - 1) + c);
      add(pair, k);
    }
    // Block i sees a few map columns now and then.
    if (m > 0 && i % 3 == 0) {
      std::vector<int> seen = own;
      const int first = static_cast<int>(rng() % m);
      for (int c = 0; c < std::min(m, 4); ++c) seen.push_back(k * n + (first + c) % m);
      add(seen, 2 * static_cast<int>(seen.size()));
    }
  }
  // Enough map observations for the map to be determined on its own too.
  std::vector<int> map_columns;
  for (int c = 0; c < m; ++c) map_columns.push_back(k * n + c);
  if (m > 0) add(map_columns, m);
  return F;
}

double MaxRelative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

struct Sizes {
  int k, n, m;
};

class ChainMapCovarianceTest : public ::testing::TestWithParam<Sizes> {};

TEST_P(ChainMapCovarianceTest, BlocksAreThoseOfTheDenseInverse) {
  const auto [k, n, m] = GetParam();
  std::mt19937_64 rng(42 + k + 10 * n + 100 * m);
  const Eigen::MatrixXd F = RandomChainMapInformation(k, n, m, rng);
  const Eigen::MatrixXd Sigma = F.inverse();
  const ChainMapCovariance covariance(F.sparseView(), k, n);
  ASSERT_EQ(covariance.MapSize(), m);
  const int c0 = k * n;
  double worst = 0.0;
  if (m > 0) worst = MaxRelative(covariance.MapCovariance(), Sigma.bottomRightCorner(m, m));
  for (int i = 0; i < n; ++i) {
    worst =
        std::max(worst, MaxRelative(covariance.ChainMarginal(i), Sigma.block(k * i, k * i, k, k)));
    if (m > 0) {
      worst =
          std::max(worst, MaxRelative(covariance.ChainMapCross(i), Sigma.block(k * i, c0, k, m)));
    } else {
      EXPECT_EQ(covariance.ChainMapCross(i).rows(), k);
      EXPECT_EQ(covariance.ChainMapCross(i).cols(), 0);
    }
  }
  // An arbitrary linear map of everything.
  Eigen::MatrixXd L = Eigen::MatrixXd::Random(5, c0 + m);
  worst = std::max(worst, MaxRelative(covariance.CovarianceOf(L), L * Sigma * L.transpose()));
  EXPECT_LT(worst, 1e-9) << "k " << k << " n " << n << " m " << m;
}

INSTANTIATE_TEST_SUITE_P(Sizes, ChainMapCovarianceTest,
                         ::testing::Values(Sizes{3, 40, 14}, Sizes{3, 1, 6}, Sizes{2, 25, 0},
                                           Sizes{3, 0, 9}, Sizes{1, 200, 3}));

TEST(ChainMapCovarianceTest, RefusesAnInformationOutsideTheBand) {
  std::mt19937_64 rng(7);
  Eigen::MatrixXd F = RandomChainMapInformation(3, 6, 4, rng);
  F(0, 9) = F(9, 0) = 0.1;  // blocks 0 and 3
  EXPECT_THROW(ChainMapCovariance(F.sparseView(), 3, 6), std::invalid_argument);
  EXPECT_THROW(ChainMapCovariance(F.sparseView(), 3, 8), std::invalid_argument);  // too small
}

TEST(ChainMapCovarianceTest, SingularInformationSaysWhere) {
  std::mt19937_64 rng(8);
  Eigen::MatrixXd F = RandomChainMapInformation(3, 6, 4, rng);
  // Map column 2 is seen by nothing: its direction is undetermined.
  F.row(18 + 2).setZero();
  F.col(18 + 2).setZero();
  try {
    ChainMapCovariance covariance(F.sparseView(), 3, 6);
    FAIL() << "a singular map part was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("map column 2"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd G = RandomChainMapInformation(3, 6, 4, rng);
  G.block(6, 0, 3, G.cols()).setZero();
  G.block(0, 6, G.rows(), 3).setZero();
  EXPECT_THROW(ChainMapCovariance(G.sparseView(), 3, 6), std::runtime_error);
}

}  // namespace
}  // namespace camnet
