// The chi-square CDF and quantile (camnet/eval/chi2.h).

#include "camnet/eval/chi2.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace camnet {
namespace {

constexpr double kEps = 1e-16;
constexpr int kMaxIterations = 100000;

// P(a, x) by its power series, for x < a + 1 (Numerical Recipes 6.2).
double GammaPSeries(double a, double x) {
  double ap = a;
  double term = 1.0 / a;
  double sum = term;
  for (int n = 0; n < kMaxIterations; ++n) {
    ap += 1.0;
    term *= x / ap;
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) = 1 - P(a, x) by its continued fraction (modified Lentz), for x >= a + 1.
double GammaQContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

void CheckDof(double dof, const char* where) {
  if (!std::isfinite(dof) || dof <= 0.0) {
    throw std::invalid_argument(std::string(where) + ": degrees of freedom must be > 0, got " +
                                std::to_string(dof));
  }
}

void CheckProbability(double p, const char* where) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument(std::string(where) + ": p must lie in (0, 1), got " +
                                std::to_string(p));
  }
}

}  // namespace

namespace {

// P(X <= x) and P(X > x), the one computed directly and the other as its complement: the
// series where it converges fast (the lower tail), the continued fraction above (the upper).
struct Chi2Tails {
  double lower = 0.0;
  double upper = 1.0;
};

Chi2Tails Tails(double x, double dof, const char* where) {
  CheckDof(dof, where);
  if (std::isnan(x)) throw std::invalid_argument(std::string(where) + ": x is NaN");
  if (x <= 0.0) return {0.0, 1.0};
  if (std::isinf(x)) return {1.0, 0.0};
  const double a = 0.5 * dof;
  const double h = 0.5 * x;
  if (h < a + 1.0) {
    const double p = GammaPSeries(a, h);
    return {p, 1.0 - p};
  }
  const double q = GammaQContinuedFraction(a, h);
  return {1.0 - q, q};
}

}  // namespace

double Chi2Cdf(double x, double dof) { return Tails(x, dof, "Chi2Cdf").lower; }

double Chi2Sf(double x, double dof) { return Tails(x, dof, "Chi2Sf").upper; }

double NoncentralChi2Sf(double x, double dof, double noncentrality) {
  CheckDof(dof, "NoncentralChi2Sf");
  if (!std::isfinite(noncentrality) || noncentrality < 0.0) {
    throw std::invalid_argument(
        "NoncentralChi2Sf: the non-centrality must be finite and >= 0, got " +
        std::to_string(noncentrality));
  }
  if (std::isnan(x)) throw std::invalid_argument("NoncentralChi2Sf: x is NaN");
  if (noncentrality == 0.0) return Chi2Sf(x, dof);
  // Poisson weights of mean m = l / 2, in logs (e^-m underflows past m ~ 745). Beyond 40
  // standard deviations of the mode a weight is below e^-800 of the largest: nothing.
  const double m = 0.5 * noncentrality;
  const double spread = 40.0 * std::sqrt(m) + 40.0;
  const int first = static_cast<int>(std::max(0.0, std::floor(m - spread)));
  const int last = static_cast<int>(std::ceil(m + spread));
  const double log_m = std::log(m);
  double sum = 0.0;
  for (int j = first; j <= last; ++j) {
    const double log_weight = -m + j * log_m - std::lgamma(j + 1.0);
    if (log_weight < -745.0) continue;
    sum += std::exp(log_weight) * Chi2Sf(x, dof + 2.0 * j);
  }
  return std::min(1.0, sum);
}

double NormalQuantile(double p) {
  CheckProbability(p, "NormalQuantile");
  // Acklam's coefficients: relative error 1.15e-9 before refinement.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - kLow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p with Phi from erfc (accurate in both tails).
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double WilsonHilfertyChi2Quantile(double p, double dof) {
  CheckDof(dof, "WilsonHilfertyChi2Quantile");
  CheckProbability(p, "WilsonHilfertyChi2Quantile");
  const double a = 2.0 / (9.0 * dof);
  const double s = 1.0 - a + NormalQuantile(p) * std::sqrt(a);
  return dof * std::max(s, 0.0) * s * s;
}

double Chi2Quantile(double p, double dof) {
  CheckDof(dof, "Chi2Quantile");
  CheckProbability(p, "Chi2Quantile");
  // Bracket [lo, hi] with F(lo) < p <= F(hi), then Newton steps kept inside the bracket (a step
  // that leaves it is replaced by bisection), so the iteration cannot diverge in the tails.
  double x = WilsonHilfertyChi2Quantile(p, dof);
  if (!(x > 0.0)) x = dof;
  double lo = 0.0;
  double hi = std::max(x, 1.0);
  while (Chi2Cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
  }
  x = std::clamp(x, lo, hi);
  const double a = 0.5 * dof;
  for (int i = 0; i < 2000; ++i) {
    const double f = Chi2Cdf(x, dof) - p;
    if (f < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    // The chi-square density, in logs so large dof do not overflow.
    const double log_pdf =
        (a - 1.0) * std::log(x) - 0.5 * x - a * std::numbers::ln2 - std::lgamma(a);
    const double pdf = std::exp(log_pdf);
    double next = pdf > 0.0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-15 * x || hi - lo <= 1e-15 * hi) return next;
    x = next;
  }
  return x;
}

NeesBand AverageNeesBand(int num_runs, int dof, double confidence) {
  if (num_runs < 1 || dof < 1) {
    throw std::invalid_argument("AverageNeesBand: need num_runs >= 1 and dof >= 1, got " +
                                std::to_string(num_runs) + " and " + std::to_string(dof));
  }
  CheckProbability(confidence, "AverageNeesBand (confidence)");
  const double alpha = 1.0 - confidence;
  const double k = static_cast<double>(num_runs) * dof;
  return NeesBand{Chi2Quantile(0.5 * alpha, k) / num_runs,
                  Chi2Quantile(1.0 - 0.5 * alpha, k) / num_runs};
}

}  // namespace camnet
