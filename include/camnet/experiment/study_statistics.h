#pragma once
// The statistics the Monte Carlo studies report over seeds (docs/ekf_consistency.md and
// docs/smoother_network.md, Consistency): means that skip what a seed could not compute, the
// pooled NEES against its chi-square band, the joint NEES of each seed's cameras at once, the
// Student-t interval on the per-seed averages, and the optimality gap against a solve started
// at the truth.

#include <string>
#include <vector>

#include "camnet/eval/chi2.h"
#include "camnet/eval/mean_interval.h"

namespace camnet {

// The mean of the finite values (NaN when there are none): a seed whose back-end could not
// give a number (a camera it did not map, a covariance that failed) is left out, not a NaN
// that spreads through the study.
double FiniteMean(const std::vector<double>& values);
// The median of the finite values (NaN when there are none).
double FiniteMedian(const std::vector<double>& values);
// The smallest and the largest of the finite values (NaN when there are none).
double FiniteMin(const std::vector<double>& values);
double FiniteMax(const std::vector<double>& values);

// Every value as an independent d-dof NEES sample against the band of their average.
struct PooledNees {
  double average = 0.0;  // NaN without samples
  int samples = 0;
  int dof = 0;
  NeesBand band;  // of the average of `samples` values (zero-width without samples)
  bool inside = false;
};
// Non-finite values are left out. Throws std::invalid_argument for dof < 1.
PooledNees PoolNees(const std::vector<double>& values, int dof);

// Each seed's joint NEES (all its cameras at once, chi-square with dof_per_seed[i] dof); the
// seeds are independent, so the sum is chi-square with the summed dof.
struct JointNees {
  double per_dof = 0.0;  // sum of NEES / sum of dof
  int seeds = 0;         // seeds with a finite NEES and dof > 0
  int dof = 0;
  double lower = 0.0;  // the 95 % band of per_dof
  double upper = 0.0;
  bool inside = false;
};
// nees and dof are per seed and of the same length (std::invalid_argument otherwise). `seeds`
// is 0 (and the rest zero) when no seed has a finite value.
JointNees SumJointNees(const std::vector<double>& nees, const std::vector<int>& dof);

// The per-seed averages of one chart's camera NEES: independent across seeds even though one
// seed's cameras share its drift, so the Student-t interval on their mean holds anyway.
struct PerSeedNees {
  MeanInterval interval;  // of the seeds' averages (count 0 with fewer than two seeds)
  double median = 0.0;
  bool contains_dof = false;  // the interval contains the expected value (the dof)
};
// per_seed[i] is seed i's camera NEES values; non-finite ones are left out and a seed with none
// left is skipped.
PerSeedNees PerSeedAverages(const std::vector<std::vector<double>>& per_seed, int dof);

// How far an answer's cost is above a truth-started solve's, over seeds.
struct OptimalityGap {
  double relative_tolerance = 1e-4;
  int seeds_above = 0;       // gap > tolerance
  int seeds_compared = 0;    // both costs finite
  double largest_gap = 0.0;  // max over seeds of (cost - truth_cost) / truth_cost, or 0
};
// cost and truth_cost per seed (same length, std::invalid_argument otherwise).
OptimalityGap OptimalityGapOf(const std::vector<double>& cost,
                              const std::vector<double>& truth_cost,
                              double relative_tolerance = 1e-4);

}  // namespace camnet
