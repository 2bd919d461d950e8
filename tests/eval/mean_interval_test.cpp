// StudentTQuantile against printed t tables; StudentTMeanInterval's coverage by Monte Carlo.

#include "camnet/eval/mean_interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "camnet/eval/chi2.h"

namespace camnet {
namespace {

TEST(StudentTQuantile, MatchesTheTables) {
  // Two-sided 95 % and 99 % points (Fisher & Yates; any statistics table).
  struct Row {
    double dof, t975, t995;
  };
  for (const Row& r : {Row{1, 12.7062, 63.6567}, Row{2, 4.3027, 9.9248}, Row{3, 3.1824, 5.8409},
                       Row{5, 2.5706, 4.0321}, Row{10, 2.2281, 3.1693}, Row{19, 2.0930, 2.8609},
                       Row{30, 2.0423, 2.7500}, Row{79, 1.9905, 2.6395}}) {
    const double tol = r.dof < 5 ? 1e-2 : (r.dof < 10 ? 1e-3 : 3e-5);
    EXPECT_NEAR(StudentTQuantile(0.975, r.dof), r.t975, tol * r.t975 + 1e-4) << r.dof;
    EXPECT_NEAR(StudentTQuantile(0.995, r.dof), r.t995, tol * r.t995 + 1e-4) << r.dof;
    EXPECT_NEAR(StudentTQuantile(0.025, r.dof), -StudentTQuantile(0.975, r.dof), 1e-12);
  }
  // Toward the normal quantile as the degrees of freedom grow.
  EXPECT_NEAR(StudentTQuantile(0.975, 1e6), NormalQuantile(0.975), 1e-5);
  EXPECT_THROW(StudentTQuantile(0.975, 0.5), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(1.0, 5), std::invalid_argument);
}

TEST(StudentTMeanInterval, IsMeanPlusMinusTTimesTheStandardError) {
  const std::vector<double> v = {1.0, 2.0, 3.0, 4.0, std::numeric_limits<double>::quiet_NaN()};
  const MeanInterval i = StudentTMeanInterval(v);
  EXPECT_EQ(i.count, 4);
  EXPECT_DOUBLE_EQ(i.mean, 2.5);
  // s = sqrt(5/3), t_0.975(3) = 3.1824 (table).
  EXPECT_NEAR(i.upper - i.mean, 3.1824 * std::sqrt(5.0 / 3.0) / 2.0, 2e-2);
  EXPECT_NEAR(i.mean - i.lower, i.upper - i.mean, 1e-12);
  EXPECT_THROW(StudentTMeanInterval({1.0}), std::invalid_argument);
  EXPECT_THROW(StudentTMeanInterval({1.0, 2.0}, 1.0), std::invalid_argument);
}

// The interval's point: runs of 7 strongly correlated 6-dof NEES values. The pooled chi-square
// band, which takes the 140 values as independent, rejects a consistent estimator far more than
// 5 % of the time; the interval on the per-run means covers the true mean (6) about 95 % of the
// time.
TEST(StudentTMeanInterval, CoversTheMeanOfCorrelatedRunsWhereThePooledBandDoesNot) {
  std::mt19937_64 rng(20261216);
  std::normal_distribution<double> normal;
  constexpr int kTrials = 2000, kRuns = 20, kCameras = 7, kDof = 6;
  constexpr double kShared = 0.9;  // correlation of one run's cameras' errors
  const NeesBand band = AverageNeesBand(kRuns * kCameras, kDof);
  int covered = 0, pooled_inside = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<double> run_means;
    double pooled = 0.0;
    for (int run = 0; run < kRuns; ++run) {
      double shared[kDof];
      for (double& s : shared) s = normal(rng);
      double run_sum = 0.0;
      for (int c = 0; c < kCameras; ++c) {
        double nees = 0.0;
        for (int d = 0; d < kDof; ++d) {
          // Unit variance per component, so each camera's NEES is chi-square(6).
          const double e = std::sqrt(kShared) * shared[d] + std::sqrt(1.0 - kShared) * normal(rng);
          nees += e * e;
        }
        run_sum += nees;
      }
      run_means.push_back(run_sum / kCameras);
      pooled += run_sum;
    }
    covered += StudentTMeanInterval(run_means).Contains(kDof) ? 1 : 0;
    pooled_inside += band.Contains(pooled / (kRuns * kCameras)) ? 1 : 0;
  }
  const double coverage = static_cast<double>(covered) / kTrials;
  EXPECT_GT(coverage, 0.92);
  EXPECT_LT(coverage, 0.975);
  EXPECT_LT(static_cast<double>(pooled_inside) / kTrials, 0.8);
}

}  // namespace
}  // namespace camnet
