// Student-t quantile and the interval on a mean (camnet/eval/mean_interval.h).

#include "camnet/eval/mean_interval.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "camnet/eval/chi2.h"

namespace camnet {

double StudentTQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("StudentTQuantile: p must be in (0, 1), got " + std::to_string(p));
  }
  if (!std::isfinite(dof) || dof < 1.0) {
    throw std::invalid_argument("StudentTQuantile: degrees of freedom must be >= 1, got " +
                                std::to_string(dof));
  }
  if (dof == 1.0) return std::tan(std::numbers::pi * (p - 0.5));  // Cauchy
  if (dof == 2.0) return (2.0 * p - 1.0) / std::sqrt(2.0 * p * (1.0 - p));
  const double z = NormalQuantile(p);
  const double z2 = z * z;
  const double g1 = z * (z2 + 1.0) / 4.0;
  const double g2 = z * ((5.0 * z2 + 16.0) * z2 + 3.0) / 96.0;
  const double g3 = z * (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) / 384.0;
  const double g4 =
      z * ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) / 92160.0;
  const double v = 1.0 / dof;
  return z + v * (g1 + v * (g2 + v * (g3 + v * g4)));
}

MeanInterval StudentTMeanInterval(const std::vector<double>& values, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("StudentTMeanInterval: confidence must be in (0, 1), got " +
                                std::to_string(confidence));
  }
  MeanInterval out;
  double sum = 0.0;
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    sum += x;
    ++out.count;
  }
  if (out.count < 2) {
    throw std::invalid_argument("StudentTMeanInterval: needs at least two finite values, got " +
                                std::to_string(out.count));
  }
  out.mean = sum / out.count;
  double squares = 0.0;
  for (double x : values) {
    if (std::isfinite(x)) squares += (x - out.mean) * (x - out.mean);
  }
  const double sd = std::sqrt(squares / (out.count - 1));
  const double half =
      StudentTQuantile(0.5 * (1.0 + confidence), out.count - 1) * sd / std::sqrt(out.count);
  out.lower = out.mean - half;
  out.upper = out.mean + half;
  return out;
}

}  // namespace camnet
