#pragma once
// The EKF consistency study over seeds (`camnet experiment nees`, docs/ekf_consistency.md): each
// seed simulates the scenario on the fast observation path, maps it with the EKF through
// RunMapping and scores it against the simulator's truth: the average NEES of every camera
// pose (6 dof) and of the final robot pose (3 dof) against the chi-square band for that many
// runs, per camera and pooled. Options isolate the causes of inconsistency: scaled odometry
// noise, the true lenses instead of the calibrations, no intrinsics term in C_w, another gate,
// another shared-error model, immediate placement, plain Jacobians, Jacobians at the truth.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "camnet/estimation/ekf/ekf_linearity_probe.h"
#include "camnet/experiment/seed_runner.h"
#include "camnet/experiment/study_statistics.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/sim/scenario.h"

namespace camnet {

struct NeesStudyOptions {
  Scenario scenario;  // noise already scaled as asked
  // The pipeline's and the EKF's settings; with config.ekf.truth_jacobians (the ideal EKF)
  // each seed's EKF linearizes at that seed's ground truth.
  MappingConfig config;
  bool true_intrinsics = false;  // measure with the simulator's lenses (uncertainty zero)
  // Run the EKF with its linearity probe (EkfLinearityProbe; NeesSeedResult::linearity).
  bool linearity_probe = false;
};

struct NeesSeedResult {
  int seed = 0;
  std::map<int, double> camera_nees;  // per mapped camera
  double robot_nees = 0.0;
  double camera_rmse_m = 0.0;
  double ate_m = 0.0;
  double dr_ate_m = 0.0;
  double dr_camera_rmse_m = 0.0;
  // The dead reckoning (the same EKF without updates: cameras placed, never measured again).
  std::map<int, double> dr_camera_nees;
  double dr_robot_nees = 0.0;
  double measurement_nees = 0.0;  // mean over the run's measurements of z vs truth with C_w
  int accepted = 0;
  int rejected = 0;
  int delayed_placements = 0;
  double seconds = 0.0;
  std::optional<EkfLinearityReport> linearity;  // with NeesStudyOptions::linearity_probe
};

NeesSeedResult RunNeesSeed(const NeesStudyOptions& options, int seed);

struct NeesStudySummary {
  std::map<int, PooledNees> cameras;  // per camera id, over seeds
  PooledNees cameras_pooled;
  PooledNees robot_final;
  PooledNees dead_reckoning_cameras_pooled;  // the dead reckoning's, as above
  PooledNees dead_reckoning_robot_final;
  std::map<int, PooledNees> dead_reckoning_cameras;
  double camera_position_rmse_m = 0.0;  // means over seeds
  double dead_reckoning_camera_position_rmse_m = 0.0;
  double robot_ate_m = 0.0;
  double odometry_only_ate_m = 0.0;
  double measurement_nees = 0.0;
  double gated_out_fraction = 0.0;
  double seconds_per_seed = 0.0;
  int gated_out = 0;  // over all seeds
  int observations = 0;
  int delayed_placements = 0;
};

NeesStudySummary SummarizeNeesStudy(const std::vector<NeesSeedResult>& results);

// The study's JSON document (`--out`): the settings that ran, then the summary, then (when not
// empty) `linearity_json`, a JSON object (LinearitySummaryJson), as "linearity".
std::string NeesStudyJson(const std::string& scenario_file, int seeds, int first_seed,
                          double odometry_noise_scale, const NeesStudyOptions& options,
                          const NeesStudySummary& summary, const std::string& linearity_json = "");

}  // namespace camnet
