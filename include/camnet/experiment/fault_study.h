#pragma once
// The faults study (`camnet experiment faults`, docs/reliability.md): each seed simulates the
// scenario twice, clean and with its faults (camnet/sim/faults.h: outlier detections, a moved
// camera, ...), maps both through RunMapping (the EKF, and the smoother's offline refinement
// unless switched off) and scores them against the simulator's truth. It reports how much the
// faults cost in camera position RMSE per back-end, and how the moved-camera test did: every
// applied move found (a report for its camera at or after the move), no report on the clean
// run, no report on a camera that did not move.

#include <limits>
#include <string>
#include <vector>

#include "camnet/io/results.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/sim/scenario.h"

namespace camnet {

struct FaultStudyOptions {
  Scenario scenario;  // with its faults; the clean run is the same scenario without them
  MappingConfig config;
  bool smoother = true;
};

struct FaultRunResult {
  double ekf_camera_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double smoother_camera_rmse_m = std::numeric_limits<double>::quiet_NaN();
  // The same after the trajectory's SE(2) alignment (camnet/eval/metrics.h): free of the turn
  // of the whole map about the start, which only the odometry before the first camera fixes.
  double ekf_camera_rmse_aligned_m = std::numeric_limits<double>::quiet_NaN();
  double smoother_camera_rmse_aligned_m = std::numeric_limits<double>::quiet_NaN();
  int ekf_accepted = 0;
  int ekf_rejected = 0;
  int pose_failures = 0;  // detections that gave no pose (the pose fit refused them)
  int outlier_tags = 0;   // tags the simulator corrupted
  // What the moved-camera test reported: the smoother's per-pass test when it ran
  // (smoothing.move_test), else the EKF feed's.
  std::vector<CameraMoveReport> moves;
  bool smoother_move_test = false;
  // The smoother's test only: its threshold, and the statistic of every candidate split of
  // every camera (for the false-alarm law on clean runs: chi-square with 6 dof).
  double move_threshold = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> split_statistics;
  // The same splits' likelihood ratios (NaN: not solved).
  std::vector<double> split_likelihood_ratios;
  // The smoother's test on a faulty run, at the split right after an applied move (the first
  // pass of the moved camera after it): its statistic, the standard deviations of the
  // before-minus-after translation difference along world x, y, z (the detectability bound)
  // and the non-centrality m^T C^-1 m of the applied move m. NaN when there is no such split.
  double move_statistic = std::numeric_limits<double>::quiet_NaN();
  double move_likelihood_ratio = std::numeric_limits<double>::quiet_NaN();  // NaN: not solved
  double move_sigma_x_m = std::numeric_limits<double>::quiet_NaN();
  double move_sigma_y_m = std::numeric_limits<double>::quiet_NaN();
  double move_sigma_z_m = std::numeric_limits<double>::quiet_NaN();
  double move_noncentrality = std::numeric_limits<double>::quiet_NaN();
  // What the bound predicts for that split: P(chi2_6(move_noncentrality) > move_threshold), the
  // probability that the test reports it (before forward selection).
  double move_detection_probability = std::numeric_limits<double>::quiet_NaN();
  bool move_split_reported = false;  // the test reported that very split
};

struct FaultSeedResult {
  int seed = 0;
  FaultRunResult clean, faulty;
  int moves_applied = 0;   // camera moves that happened within the run
  int moves_detected = 0;  // of them, reported for the right camera at or after the move
  double max_delay_s = std::numeric_limits<double>::quiet_NaN();  // move -> report
  int false_alarms_clean = 0;                                     // reports on the clean run
  int false_alarms_faulty = 0;  // reports on the faulty run that match no applied move
};

FaultSeedResult RunFaultSeed(const FaultStudyOptions& options, int seed);

struct FaultStudySummary {
  int seeds = 0;
  double ekf_clean_m = 0.0, ekf_faulty_m = 0.0;  // means of the camera position RMSE
  double smoother_clean_m = 0.0, smoother_faulty_m = 0.0;
  double ekf_clean_aligned_m = 0.0, ekf_faulty_aligned_m = 0.0;  // aligned RMSE means
  double smoother_clean_aligned_m = 0.0, smoother_faulty_aligned_m = 0.0;
  int seeds_with_moves = 0;          // seeds where a move was applied
  int seeds_all_moves_detected = 0;  // ... and every one was found
  int seeds_false_alarm_clean = 0;   // seeds with a report on the clean run
  int seeds_false_alarm_faulty = 0;  // seeds with a report matching no move
};

FaultStudySummary SummarizeFaultStudy(const std::vector<FaultSeedResult>& results);

// The study as JSON: settings, summary and every seed's row.
std::string FaultStudyJson(const std::string& scenario_file, const std::string& faults_file,
                           int first_seed, const FaultStudyOptions& options,
                           const std::vector<FaultSeedResult>& results,
                           const FaultStudySummary& summary);

}  // namespace camnet
