#pragma once
// The chi-square distribution, for consistency bands: the average NEES of N independent runs of
// a d-dof estimate is chi-square with N d degrees of freedom divided by N, so the two-sided
// 100 (1 - alpha) % band on it is [chi2_{alpha/2}(N d) / N, chi2_{1-alpha/2}(N d) / N]
// (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to Tracking and Navigation",
// 5.4.2).
//
// Chi2Quantile is exact to ~1e-12 relative: it inverts the regularized lower incomplete gamma
// function P(k/2, x/2) (series below a + 1, Lentz continued fraction above) by safeguarded
// Newton steps, started from the Wilson-Hilferty approximation. Debian ships Boost.Math only
// as an optional header package, so camnet does not depend on it; the tests compare against it
// when it is installed, and against printed tables otherwise.

namespace camnet {

// P(X <= x) for X ~ chi-square with `dof` degrees of freedom (dof > 0; x <= 0 gives 0).
// Throws std::invalid_argument for dof <= 0 or non-finite arguments.
double Chi2Cdf(double x, double dof);

// P(X > x), the upper tail, computed directly (no 1 - Chi2Cdf cancellation in the tail).
// Throws as Chi2Cdf.
double Chi2Sf(double x, double dof);

// P(X > x) for X ~ non-central chi-square with `dof` degrees of freedom and non-centrality
// `noncentrality` = sum of the squared means of the unit-variance normals (>= 0): the power of a
// chi-square test with threshold x against a shift of that size. Summed as the Poisson mixture
// sum_j e^(-l/2) (l/2)^j / j! * P(chi2(dof + 2j) > x), l the non-centrality, over the j whose
// weight is not negligible (Johnson, Kotz & Balakrishnan, "Continuous Univariate Distributions",
// vol. 2, 29.2). Throws std::invalid_argument for dof <= 0, a negative or non-finite
// non-centrality, or x NaN.
double NoncentralChi2Sf(double x, double dof, double noncentrality);

// The p-quantile, p in (0, 1). Throws std::invalid_argument otherwise.
double Chi2Quantile(double p, double dof);

// Wilson & Hilferty (1931): chi2_p(k) ~= k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3 with z_p the
// standard-normal quantile. Relative error < 1e-3 for k >= 30; the starting point of
// Chi2Quantile and a cross-check in tests.
double WilsonHilfertyChi2Quantile(double p, double dof);

// The standard-normal p-quantile (Acklam's rational approximation refined by one Halley step on
// erfc: ~1e-15 relative).
double NormalQuantile(double p);

// The two-sided band on the average of num_runs independent d-dof NEES values.
struct NeesBand {
  double lower = 0.0;
  double upper = 0.0;
  bool Contains(double average) const { return average >= lower && average <= upper; }
};
// confidence in (0, 1), e.g. 0.95. Throws std::invalid_argument for num_runs < 1, dof < 1.
NeesBand AverageNeesBand(int num_runs, int dof, double confidence = 0.95);

}  // namespace camnet
