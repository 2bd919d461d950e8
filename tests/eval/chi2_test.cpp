// The chi-square quantiles behind the NEES bands, against Boost.Math when it is installed and
// against printed tables (Abramowitz & Stegun table 26.8; NIST/SEMATECH e-Handbook 1.3.6.7.4)
// always.

#include "camnet/eval/chi2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#if __has_include(<boost/math/distributions/chi_squared.hpp>)
#include <boost/math/distributions/chi_squared.hpp>
#define CAMNET_HAVE_BOOST_MATH 1
#endif

namespace camnet {
namespace {

TEST(Chi2Quantile, MatchesPrintedTables) {
  struct Row {
    double p, dof, quantile;
  };
  // Five significant digits as printed.
  const Row rows[] = {
      {0.95, 1, 3.8415},  {0.975, 6, 14.449},   {0.025, 6, 1.2373},   {0.999, 6, 22.458},
      {0.05, 10, 3.9403}, {0.99, 30, 50.892},   {0.975, 100, 129.56}, {0.025, 100, 74.222},
      {0.5, 2, 1.3863},   {0.001, 3, 0.024298},
  };
  for (const Row& r : rows) {
    EXPECT_NEAR(Chi2Quantile(r.p, r.dof), r.quantile, 6e-5 * r.quantile)
        << "p = " << r.p << ", dof = " << r.dof;
  }
}

TEST(Chi2Quantile, InvertsTheCdf) {
  for (double dof : {0.5, 1.0, 3.0, 6.0, 42.0, 300.0, 2100.0, 35000.0}) {
    for (double p : {1e-6, 0.001, 0.025, 0.3, 0.5, 0.9, 0.975, 0.999999}) {
      const double x = Chi2Quantile(p, dof);
      EXPECT_NEAR(Chi2Cdf(x, dof), p, 1e-12 + 1e-10 * p) << "p = " << p << ", dof = " << dof;
    }
  }
}

TEST(Chi2Cdf, ClosedFormsForTwoDegreesOfFreedomAndTheMedianOfOne) {
  // dof 2: F(x) = 1 - exp(-x/2); dof 1: F(x) = erf(sqrt(x/2)).
  for (double x : {0.01, 0.5, 2.0, 10.0, 60.0}) {
    EXPECT_NEAR(Chi2Cdf(x, 2.0), -std::expm1(-0.5 * x), 1e-14);
    EXPECT_NEAR(Chi2Cdf(x, 1.0), std::erf(std::sqrt(0.5 * x)), 1e-14);
  }
  EXPECT_EQ(Chi2Cdf(0.0, 6.0), 0.0);
  EXPECT_EQ(Chi2Cdf(-1.0, 6.0), 0.0);
}

#ifdef CAMNET_HAVE_BOOST_MATH
TEST(Chi2Quantile, AgreesWithBoostMath) {
  for (double dof : {1.0, 2.0, 6.0, 18.0, 150.0, 300.0, 2100.0}) {
    const boost::math::chi_squared dist(dof);
    for (double p : {0.0005, 0.025, 0.5, 0.975, 0.9995}) {
      EXPECT_NEAR(Chi2Quantile(p, dof), boost::math::quantile(dist, p),
                  1e-11 * boost::math::quantile(dist, p))
          << "p = " << p << ", dof = " << dof;
    }
  }
}
#endif

TEST(WilsonHilferty, IsCloseForManyDegreesOfFreedom) {
  for (double dof : {30.0, 300.0, 2100.0}) {
    for (double p : {0.025, 0.975}) {
      EXPECT_NEAR(WilsonHilfertyChi2Quantile(p, dof) / Chi2Quantile(p, dof), 1.0, 1e-3);
    }
  }
}

TEST(NormalQuantile, IsTheInverseOfThePhiFunction) {
  for (double p : {1e-10, 0.001, 0.025, 0.5, 0.8, 0.975, 1 - 1e-10}) {
    const double z = NormalQuantile(p);
    EXPECT_NEAR(0.5 * std::erfc(-z / std::sqrt(2.0)), p, 1e-15 + 1e-13 * p);
  }
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-14);
}

TEST(AverageNeesBand, IsTheChiSquareBandOfTheSumDividedByTheRuns) {
  const NeesBand one = AverageNeesBand(1, 6);
  EXPECT_NEAR(one.lower, 1.2373, 1e-4);
  EXPECT_NEAR(one.upper, 14.449, 1e-3);
  // 50 runs of 6 dof: chi2(300) quantiles / 50 (table: 253.912, 349.874).
  const NeesBand band = AverageNeesBand(50, 6);
  EXPECT_NEAR(band.lower, 253.912 / 50, 1e-3);
  EXPECT_NEAR(band.upper, 349.874 / 50, 1e-3);
  EXPECT_TRUE(band.Contains(6.0));
  EXPECT_FALSE(band.Contains(7.5));
  // The band narrows around d as runs accumulate.
  const NeesBand many = AverageNeesBand(5000, 3);
  EXPECT_NEAR(many.lower, 3.0, 0.1);
  EXPECT_NEAR(many.upper, 3.0, 0.1);
}

TEST(Chi2Sf, IsOneMinusTheCdfAndExactInTheFarTail) {
  for (double dof : {1.0, 2.0, 6.0, 30.0}) {
    for (double x : {0.01, 1.0, 6.0, 25.0, 80.0}) {
      EXPECT_NEAR(Chi2Sf(x, dof), 1.0 - Chi2Cdf(x, dof), 1e-13) << "x " << x << " dof " << dof;
    }
  }
  // Two degrees of freedom: P(X > x) = exp(-x / 2), also where 1 - Cdf has no digits left.
  for (double x : {1.0, 40.0, 200.0, 1000.0}) {
    EXPECT_NEAR(Chi2Sf(x, 2.0), std::exp(-0.5 * x), 1e-12 * std::exp(-0.5 * x)) << x;
  }
  EXPECT_EQ(Chi2Sf(0.0, 6.0), 1.0);
  EXPECT_EQ(Chi2Sf(INFINITY, 6.0), 0.0);
}

// One degree of freedom has a closed form: X = (Z + sqrt(l))^2, so
// P(X > x) = Phi(-sqrt(x) - sqrt(l)) + Phi(-sqrt(x) + sqrt(l)).
TEST(NoncentralChi2Sf, MatchesTheClosedFormForOneDegreeOfFreedom) {
  const auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  for (double l : {0.01, 0.5, 3.0, 10.7, 38.4, 150.0, 1114.0}) {
    for (double x : {0.5, 6.0, 25.06, 29.08, 200.0}) {
      const double exact = phi(-std::sqrt(x) - std::sqrt(l)) + phi(-std::sqrt(x) + std::sqrt(l));
      EXPECT_NEAR(NoncentralChi2Sf(x, 1.0, l), exact, 1e-10 + 1e-9 * exact)
          << "x " << x << ", non-centrality " << l;
    }
  }
}

// Six degrees of freedom (the moved-camera test): against 200 000 seeded draws of the sum of six
// squared unit normals with means whose squares add to l, within 4.5 binomial standard errors;
// and l = 0 is the central distribution.
TEST(NoncentralChi2Sf, MatchesDrawsForSixDegreesOfFreedom) {
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> normal;
  struct Case {
    double l, x;
  };
  for (const Case c : {Case{4.2, 29.08}, Case{30.6, 25.06}, Case{43.8, 29.08}, Case{12.0, 10.0}}) {
    // The shift along a direction that is not an axis: only the squared length matters.
    const double mean[6] = {0.5, -0.3, 0.2, 0.6, -0.4, 0.3};
    double norm2 = 0.0;
    for (double v : mean) norm2 += v * v;
    const double scale = std::sqrt(c.l / norm2);
    constexpr int kDraws = 200000;
    int above = 0;
    for (int i = 0; i < kDraws; ++i) {
      double t = 0.0;
      for (double v : mean) {
        const double z = normal(rng) + scale * v;
        t += z * z;
      }
      above += t > c.x;
    }
    const double p = NoncentralChi2Sf(c.x, 6.0, c.l);
    const double sampled = static_cast<double>(above) / kDraws;
    EXPECT_NEAR(sampled, p, 4.5 * std::sqrt(p * (1.0 - p) / kDraws) + 1e-5)
        << "non-centrality " << c.l << ", threshold " << c.x;
  }
  for (double x : {1.0, 22.4577, 29.08}) {
    EXPECT_DOUBLE_EQ(NoncentralChi2Sf(x, 6.0, 0.0), Chi2Sf(x, 6.0));
  }
  // The power grows with the shift.
  double previous = 0.0;
  for (double l = 0.0; l <= 200.0; l += 5.0) {
    const double p = NoncentralChi2Sf(29.08, 6.0, l);
    EXPECT_GE(p, previous - 1e-13) << l;  // rounding near 1
    previous = p;
  }
  EXPECT_GT(previous, 1.0 - 1e-12);
}

TEST(Chi2, RefusesMeaninglessArguments) {
  EXPECT_THROW(NoncentralChi2Sf(1.0, 6.0, -1.0), std::invalid_argument);
  EXPECT_THROW(NoncentralChi2Sf(1.0, 6.0, NAN), std::invalid_argument);
  EXPECT_THROW(NoncentralChi2Sf(1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(NoncentralChi2Sf(NAN, 6.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Chi2Sf(NAN, 6.0), std::invalid_argument);
  EXPECT_THROW(Chi2Quantile(0.0, 6), std::invalid_argument);
  EXPECT_THROW(Chi2Quantile(1.0, 6), std::invalid_argument);
  EXPECT_THROW(Chi2Quantile(0.5, 0), std::invalid_argument);
  EXPECT_THROW(Chi2Cdf(1.0, -2), std::invalid_argument);
  EXPECT_THROW(AverageNeesBand(0, 6), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
