#pragma once
// A confidence interval on the mean of independent runs' values, for consistency checks where
// the values inside one run are correlated. The pooled chi-square band (chi2.h) treats every
// camera pose of every run as an independent sample; the cameras of one run share its drift and
// its gauge, so their NEES values move together and that band is too narrow. The per-run
// averages are independent, and the Student-t interval on their mean needs no more than that
// (and a roughly normal mean, which the central limit theorem gives for tens of runs).

#include <vector>

namespace camnet {

// The p-quantile of Student's t with `dof` degrees of freedom (dof >= 1, p in (0, 1)). Exact
// closed forms for dof 1 and 2; above, the Cornish-Fisher expansion in 1/dof about the normal
// quantile to the fourth order (Abramowitz & Stegun 26.7.5), whose relative error for p in
// [0.005, 0.995] is below 1 % at dof 3 and 4, 1e-3 from dof 5 and 3e-5 from dof 10 (against
// printed tables). Throws std::invalid_argument otherwise.
double StudentTQuantile(double p, double dof);

struct MeanInterval {
  int count = 0;  // values used (the finite ones)
  double mean = 0.0;
  double lower = 0.0;  // mean -+ t_{(1+c)/2}(n-1) s / sqrt(n)
  double upper = 0.0;
  bool Contains(double value) const { return value >= lower && value <= upper; }
};

// The two-sided interval on the mean of `values` (non-finite ones are left out) at `confidence`
// in (0, 1). Throws std::invalid_argument when fewer than two finite values remain.
MeanInterval StudentTMeanInterval(const std::vector<double>& values, double confidence = 0.95);

}  // namespace camnet
