#include "camnet/experiment/study_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace camnet {
namespace {

constexpr double kStatNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> Finite(const std::vector<double>& values) {
  std::vector<double> out;
  for (double x : values) {
    if (std::isfinite(x)) out.push_back(x);
  }
  return out;
}

}  // namespace

double FiniteMean(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    sum += x;
    ++n;
  }
  return n == 0 ? kStatNaN : sum / n;
}

double FiniteMin(const std::vector<double>& values) {
  const std::vector<double> v = Finite(values);
  return v.empty() ? kStatNaN : *std::min_element(v.begin(), v.end());
}

double FiniteMax(const std::vector<double>& values) {
  const std::vector<double> v = Finite(values);
  return v.empty() ? kStatNaN : *std::max_element(v.begin(), v.end());
}

double FiniteMedian(const std::vector<double>& values) {
  std::vector<double> v = Finite(values);
  if (v.empty()) return kStatNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return 0.5 * (v[(n - 1) / 2] + v[n / 2]);
}

PooledNees PoolNees(const std::vector<double>& values, int dof) {
  if (dof < 1) throw std::invalid_argument("PoolNees: dof must be >= 1");
  PooledNees out;
  out.dof = dof;
  const std::vector<double> v = Finite(values);
  out.samples = static_cast<int>(v.size());
  out.average = FiniteMean(v);
  if (out.samples == 0) return out;
  out.band = AverageNeesBand(out.samples, dof);
  out.inside = out.band.Contains(out.average);
  return out;
}

JointNees SumJointNees(const std::vector<double>& nees, const std::vector<int>& dof) {
  if (nees.size() != dof.size()) {
    throw std::invalid_argument("SumJointNees: " + std::to_string(nees.size()) + " values but " +
                                std::to_string(dof.size()) + " dof counts");
  }
  JointNees out;
  double sum = 0.0;
  for (std::size_t i = 0; i < nees.size(); ++i) {
    if (!std::isfinite(nees[i]) || dof[i] <= 0) continue;
    sum += nees[i];
    out.dof += dof[i];
    ++out.seeds;
  }
  if (out.dof == 0) return out;
  out.per_dof = sum / out.dof;
  const NeesBand band = AverageNeesBand(1, out.dof);
  out.lower = band.lower / out.dof;
  out.upper = band.upper / out.dof;
  out.inside = band.Contains(sum);
  return out;
}

PerSeedNees PerSeedAverages(const std::vector<std::vector<double>>& per_seed, int dof) {
  std::vector<double> means;
  for (const std::vector<double>& seed : per_seed) {
    const double mean = FiniteMean(seed);
    if (std::isfinite(mean)) means.push_back(mean);
  }
  PerSeedNees out;
  out.median = FiniteMedian(means);
  if (means.size() < 2) return out;
  out.interval = StudentTMeanInterval(means);
  out.contains_dof = out.interval.Contains(dof);
  return out;
}

OptimalityGap OptimalityGapOf(const std::vector<double>& cost,
                              const std::vector<double>& truth_cost, double relative_tolerance) {
  if (cost.size() != truth_cost.size()) {
    throw std::invalid_argument("OptimalityGapOf: " + std::to_string(cost.size()) + " costs but " +
                                std::to_string(truth_cost.size()) + " truth-started costs");
  }
  OptimalityGap out;
  out.relative_tolerance = relative_tolerance;
  for (std::size_t i = 0; i < cost.size(); ++i) {
    const double gap = (cost[i] - truth_cost[i]) / truth_cost[i];
    if (!std::isfinite(gap)) continue;
    ++out.seeds_compared;
    out.largest_gap = std::max(out.largest_gap, gap);
    out.seeds_above += gap > relative_tolerance ? 1 : 0;
  }
  return out;
}

}  // namespace camnet
