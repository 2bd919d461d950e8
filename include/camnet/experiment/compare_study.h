#pragma once
// The filter-vs-smoother study over seeds (`camnet experiment compare`,
// docs/filter_vs_smoother.md): each seed simulates the scenario on the fast observation path,
// maps it once through RunMapping (the EKF and the smoother's offline refinement on the same
// calibrations and measurements), and scores both maps and the dead reckoning against the
// simulator's truth. The summary holds the means over seeds, the consistency tests of the
// camera maps in both charts (pooled, joint, per seed), the smoother's optimality gap and, when
// asked, both back-ends' efficiency against each seed's Cramér–Rao bound (docs/accuracy.md).

#include <array>
#include <map>
#include <string>
#include <vector>

#include "camnet/eval/efficiency.h"
#include "camnet/experiment/seed_runner.h"
#include "camnet/experiment/study_statistics.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/smoothing.h"
#include "camnet/sim/scenario.h"

namespace camnet {

struct CompareStudyOptions {
  Scenario scenario;  // noise already scaled as asked
  // Pipeline, EKF and smoother settings. With config.ekf.truth_jacobians (the ideal EKF) each
  // seed's EKF linearizes at that seed's ground truth.
  MappingConfig config;
  // Also solve each seed's smoother problem from the truth, for the optimality gap.
  bool check_optimum = false;
  // Give every camera the simulator's intrinsics, held fixed in the smoother (takes the
  // calibration's error out of the poses' consistency).
  bool truth_intrinsics = false;
  // Also compute each seed's Cramér–Rao bound (camnet/pipeline/cramer_rao.h: the smoother's
  // problem at the truth) and compare both back-ends' cameras with it.
  bool crlb = false;
};

// What one back-end did on one seed.
struct BackendSeedResult {
  double ate_m = 0.0;
  double ate_aligned_m = 0.0;
  double alignment_turn_deg = 0.0;  // |angle| of that alignment
  double max_jump_m = 0.0;
  double camera_rmse_m = 0.0;
  double camera_rmse_aligned_m = 0.0;
  double camera_orientation_rmse_deg = 0.0;
  double robot_nees = 0.0;
  // Camera NEES per camera in each chart: [0] box-plus, [1] floor (camnet/eval/nees.h).
  std::array<std::vector<double>, 2> camera_nees;
  std::array<double, 2> camera_joint_nees = {0.0, 0.0};  // the seed's cameras at once
  int camera_joint_dof = 0;                              // 6 per camera
  // Box-plus parts: x,y (2), z (1), tilt (2), yaw (1); then the floor chart's x,y (2).
  std::array<std::vector<double>, 5> camera_nees_parts;
  double focal_rmse_px = 0.0;  // fx, fy against truth over the mapped cameras
  double principal_rmse_px = 0.0;
  double seconds = 0.0;
  bool ok = true;  // the smoother's solve and covariance worked (always true for the others)
};

struct CompareSeedResult {
  int seed = 0;
  BackendSeedResult ekf, smoother, odometry;
  std::string smoother_start;  // the start the smoother's answer came from
  std::vector<SmootherStart> starts;
  double final_cost = 0.0;        // of the smoother's answer
  double truth_start_cost = 0.0;  // check_optimum: the same problem solved from the truth
  // crlb: each back-end's cameras against the Cramér–Rao bound of this seed's problem.
  std::vector<CameraBoundComparison> ekf_bound, smoother_bound;
};

// One seed (the scenario simulated with it). Throws what simulation and mapping throw.
CompareSeedResult RunCompareSeed(const CompareStudyOptions& options, int seed);

// The consistency tests of one back-end's camera map in one chart.
struct CameraNeesTests {
  PooledNees pooled;
  JointNees joint;
  PerSeedNees per_seed;
};

// One row of the means table: a metric's mean over seeds for each back-end.
struct CompareStudyRow {
  std::string key;    // the JSON key, e.g. "robot_ate_m"
  std::string label;  // the printed label
  std::string unit;
  double ekf = 0.0;
  double smoother = 0.0;
  double odometry = 0.0;
  double mean_of_ratios = 0.0;  // smoother / ekf per seed, averaged
};

struct CompareStudySummary {
  std::vector<CompareStudyRow> rows;
  // [backend: 0 ekf, 1 smoother][chart: 0 box-plus, 1 floor].
  std::array<std::array<CameraNeesTests, 2>, 2> camera_nees;
  // [backend][part]: mean NEES of the parts x,y / z / tilt / yaw / floor x,y.
  std::array<std::array<double, 5>, 2> camera_nees_parts{};
  std::map<std::string, int> chosen_starts;  // how often each start gave the answer
  int smoother_failed_seeds = 0;
  OptimalityGap optimum;  // meaningful with check_optimum
  // crlb, [backend: 0 ekf, 1 smoother]: the efficiency over every seed, and each seed's own
  // (its cameras pooled), in seed order.
  std::array<EfficiencyReport, 2> efficiency;
  std::array<std::vector<EfficiencyRow>, 2> seed_efficiency;
};

// The names and dof of the parts, in camera_nees_parts order.
const std::array<const char*, 5>& CameraNeesPartNames();
const std::array<int, 5>& CameraNeesPartDof();

CompareStudySummary SummarizeCompareStudy(const std::vector<CompareSeedResult>& results);

// The study's JSON document (`--out`): the settings, the means per back-end and their ratios,
// the consistency tests, the efficiency (crlb: "crlb", and per seed), the starts, the
// optimality gap and every seed's row. `scenario_file`
// names the scenario in it.
std::string CompareStudyJson(const std::string& scenario_file, int first_seed,
                             double odometry_noise_scale, const CompareStudyOptions& options,
                             const std::vector<CompareSeedResult>& results,
                             const CompareStudySummary& summary);

}  // namespace camnet
