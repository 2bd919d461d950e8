#pragma once
// How close an estimator comes to the Cramér–Rao bound (io/cramer_rao_bound.h): per camera, the
// squared error of each part of its estimate against the trace of the bound's block for that
// part, and over many runs the efficiency, bound / mean squared error: 1 for an efficient
// unbiased estimator, below 1 for one that loses information (or is biased). Nothing can
// exceed 1 by more than the sampling error. docs/accuracy.md.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "camnet/eval/metrics.h"
#include "camnet/io/cramer_rao_bound.h"
#include "camnet/io/dataset.h"
#include "camnet/io/results.h"

namespace camnet {

// One camera of one run. Squared errors and the matching bound traces.
struct CameraBoundComparison {
  int cam = 0;
  double position_sq_m2 = kNaN;  // |t_est - t_true|^2, world frame
  double position_bound_m2 = kNaN;
  // After the trajectory's SE(2) alignment (MapMetrics' alignment), against the bound of the
  // aligned position; NaN when either is missing.
  double position_aligned_sq_m2 = kNaN;
  double position_aligned_bound_m2 = kNaN;
  double orientation_sq_rad2 = kNaN;  // |Log(R_est R_true^T)|^2
  double orientation_bound_rad2 = kNaN;
  double focal_sq_px2 = kNaN;      // (fx, fy) error, when the estimate has intrinsics and the
  double focal_bound_px2 = kNaN;   // bound estimates them
  double principal_sq_px2 = kNaN;  // (cx, cy)
  double principal_bound_px2 = kNaN;
  // e^T B^-1 e of the pose error (6 dof, box-plus) and of the estimated intrinsics: d on
  // average for an efficient estimator.
  double pose_whitened = kNaN;
  // The same in the floor chart at the truth: FloorChartMinus(T_est, T_true) against the bound's
  // floor-chart block (where a turn of the map about a vertical axis is a straight line).
  double pose_floor_whitened = kNaN;
  double intrinsics_whitened = kNaN;
  int intrinsics_dof = 0;
};

// Every camera of `map` that the bound and the truth know, ascending id. `alignment` is the
// map's SE(2) alignment onto the truth (TrajectoryMetrics::alignment), for the aligned rows.
std::vector<CameraBoundComparison> CompareWithBound(const GroundTruth& truth,
                                                    const MapEstimate& map,
                                                    const CramerRaoBound& bound,
                                                    const std::optional<Pose2>& alignment);

// One quantity over runs: efficiency = mean bound / mean squared error, with a 95 % interval
// from the spread of the runs' squared errors (Student t over runs, the bound held at its mean:
// the cameras of one run are correlated, the runs are not).
struct Efficiency {
  int runs = 0;
  int samples = 0;  // (run, camera) pairs
  double mean_bound = kNaN;
  double mean_squared_error = kNaN;
  double efficiency = kNaN;
  double lower = kNaN;
  double upper = kNaN;
};

struct EfficiencyRow {
  Efficiency position, position_aligned, orientation, focal, principal;
  double pose_whitened_per_dof = kNaN;  // mean e^T B^-1 e / 6
  double pose_floor_whitened_per_dof = kNaN;
  double intrinsics_whitened_per_dof = kNaN;
};

struct EfficiencyReport {
  std::map<int, EfficiencyRow> cameras;  // per camera id
  EfficiencyRow pooled;                  // every camera of every run
};

// `runs[s]` is one run's CompareWithBound. Cameras missing from a run are left out of it.
EfficiencyReport SummarizeEfficiency(const std::vector<std::vector<CameraBoundComparison>>& runs);

// The report as JSON (an object: "pooled" and "cameras", each row with position,
// position_aligned, orientation, focal, principal: {efficiency, interval, mean_bound,
// mean_squared_error, runs, samples}, and the whitened errors per dof).
std::string EfficiencyReportJson(const EfficiencyReport& report);
// One row of it, as the object the report has under "pooled".
std::string EfficiencyRowJson(const EfficiencyRow& row);
// A table for the terminal: one line per camera and the pooled one, efficiency and its
// interval for each quantity; `name` labels it (the back-end).
std::string FormatEfficiencyTable(const std::string& name, const EfficiencyReport& report);

}  // namespace camnet
