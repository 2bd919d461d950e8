// The studies' statistics against values computed by hand and against the chi-square
// distribution itself: means skip what a seed could not compute, the pooled band is the
// chi-square band of the average, the joint test sums dof, a consistent estimator's per-seed
// interval contains the dof, and the optimality gap counts seeds above the tolerance.

#include "camnet/experiment/study_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace camnet {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(StudyStatistics, MeansAndMediansSkipWhatIsNotANumber) {
  EXPECT_DOUBLE_EQ(FiniteMean({1.0, kNaN, 3.0, INFINITY}), 2.0);
  EXPECT_TRUE(std::isnan(FiniteMean({})));
  EXPECT_TRUE(std::isnan(FiniteMean({kNaN})));
  EXPECT_DOUBLE_EQ(FiniteMedian({5.0, kNaN, 1.0, 3.0}), 3.0);
  EXPECT_DOUBLE_EQ(FiniteMedian({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(FiniteMin({5.0, kNaN, 1.0, -std::numeric_limits<double>::infinity()}), 1.0);
  EXPECT_DOUBLE_EQ(FiniteMax({5.0, kNaN, 1.0}), 5.0);
  EXPECT_TRUE(std::isnan(FiniteMax({kNaN})));
}

TEST(StudyStatistics, PooledNeesUsesTheBandOfItsAverage) {
  const PooledNees p = PoolNees({5.0, 7.0, kNaN, 6.0}, 6);
  EXPECT_EQ(p.samples, 3);
  EXPECT_DOUBLE_EQ(p.average, 6.0);
  // The average of 3 chi-square(6) values is chi-square(18) / 3.
  EXPECT_NEAR(p.band.lower, Chi2Quantile(0.025, 18) / 3, 1e-12);
  EXPECT_NEAR(p.band.upper, Chi2Quantile(0.975, 18) / 3, 1e-12);
  EXPECT_TRUE(p.inside);
  EXPECT_FALSE(PoolNees({60.0, 70.0}, 6).inside);
  EXPECT_EQ(PoolNees({}, 6).samples, 0);
  EXPECT_THROW(PoolNees({1.0}, 0), std::invalid_argument);
}

TEST(StudyStatistics, JointNeesSumsTheDofOfTheSeedsThatHaveOne) {
  const JointNees j = SumJointNees({30.0, kNaN, 40.0}, {36, 36, 42});
  EXPECT_EQ(j.seeds, 2);
  EXPECT_EQ(j.dof, 78);
  EXPECT_DOUBLE_EQ(j.per_dof, 70.0 / 78.0);
  EXPECT_NEAR(j.lower, Chi2Quantile(0.025, 78) / 78, 1e-12);
  EXPECT_EQ(j.inside, 70.0 >= Chi2Quantile(0.025, 78) && 70.0 <= Chi2Quantile(0.975, 78));
  EXPECT_EQ(SumJointNees({kNaN}, {6}).seeds, 0);
  EXPECT_THROW(SumJointNees({1.0}, {}), std::invalid_argument);
}

TEST(StudyStatistics, PerSeedIntervalOfAConsistentEstimatorContainsTheDof) {
  // 40 seeds of 7 cameras, each NEES chi-square(6): the interval on the seeds' mean covers 6 in
  // about 95 % of studies; this seed's study is one of them (checked once, fixed seed).
  std::mt19937_64 rng(11);
  std::chi_squared_distribution<double> chi2(6.0);
  std::vector<std::vector<double>> per_seed(40);
  for (auto& seed : per_seed) {
    for (int c = 0; c < 7; ++c) seed.push_back(chi2(rng));
  }
  const PerSeedNees p = PerSeedAverages(per_seed, 6);
  EXPECT_EQ(p.interval.count, 40);
  EXPECT_TRUE(p.contains_dof) << p.interval.lower << " " << p.interval.upper;
  // Scaled by 3 (a covariance 3x too small) it does not.
  for (auto& seed : per_seed) {
    for (double& x : seed) x *= 3.0;
  }
  EXPECT_FALSE(PerSeedAverages(per_seed, 6).contains_dof);
  EXPECT_EQ(PerSeedAverages({{1.0}}, 6).interval.count, 0);  // one seed: no interval
}

TEST(StudyStatistics, OptimalityGapCountsSeedsAboveTheTolerance) {
  const OptimalityGap g = OptimalityGapOf({100.0, 100.5, kNaN, 200.0}, {100.0, 100.0, 1.0, 100.0});
  EXPECT_EQ(g.seeds_compared, 3);
  EXPECT_EQ(g.seeds_above, 2);
  EXPECT_DOUBLE_EQ(g.largest_gap, 1.0);
  EXPECT_THROW(OptimalityGapOf({1.0}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
