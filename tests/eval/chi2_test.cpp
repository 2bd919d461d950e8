// The chi-square quantiles behind the NEES bands, against Boost.Math when it is installed and
// against printed tables (Abramowitz & Stegun table 26.8; NIST/SEMATECH e-Handbook 1.3.6.7.4)
// always.

#include "camnet/eval/chi2.h"

#include <gtest/gtest.h>

#include <cmath>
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

TEST(Chi2, RefusesMeaninglessArguments) {
  EXPECT_THROW(Chi2Quantile(0.0, 6), std::invalid_argument);
  EXPECT_THROW(Chi2Quantile(1.0, 6), std::invalid_argument);
  EXPECT_THROW(Chi2Quantile(0.5, 0), std::invalid_argument);
  EXPECT_THROW(Chi2Cdf(1.0, -2), std::invalid_argument);
  EXPECT_THROW(AverageNeesBand(0, 6), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
