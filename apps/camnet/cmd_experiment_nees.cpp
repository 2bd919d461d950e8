// `camnet experiment nees --scenario config/office.yaml --seeds 50`: the EKF consistency study of
// docs/ekf_consistency.md (camnet/experiment/nees_study.h): the average NEES of every camera
// pose and of the final robot pose over the seeds against the chi-square band, printed, and as
// JSON with --out.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/core/limits.h"
#include "camnet/experiment/nees_linearity.h"
#include "camnet/experiment/nees_study.h"
#include "camnet/io/atomic_file.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/sim/scenario.h"

namespace camnet::cli {
namespace {

struct NeesArgs {
  std::string scenario = "config/office.yaml";
  int seeds = 50;
  int first_seed = 1;
  int threads = 2;
  double odometry_noise_scale = 1.0;
  double heading_noise_scale = 1.0;
  bool true_intrinsics = false;
  bool no_intrinsics_covariance = false;
  double gate_chi2 = EkfOptions{}.gate_chi2;
  std::string shared_error = "camera_bias";
  bool no_delayed_placement = false;
  bool plain_jacobians = false;
  bool plain_propagation = false;
  std::string ekf_jacobians;  // overrides the two above when given
  std::string out;
  bool linearity = false;
  std::string linearity_csv;
};

void PrintRow(const std::string& name, const PooledNees& p) {
  std::printf("%-12s %5d %10.3f %10.3f %10.3f  %s\n", name.c_str(), p.samples, p.average,
              p.band.lower, p.band.upper, p.inside ? "yes" : "NO");
}

void PrintSplit(const std::string& name, const NeesSplitSummary& s) {
  std::printf("%-12s %5d %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f   [%.3f, %.3f]\n",
              name.c_str(), s.nees.samples, s.nees.average, s.shadow.average, s.nonlinear.average,
              s.propagation.average, s.placement.average, s.update.average,
              s.placement_and_update.average, s.nees.band.lower, s.nees.band.upper);
}

void PrintUpdates(const std::string& name, const UpdateLinearitySummary& u) {
  std::printf("%-16s %6d %6d %9.3g %9.3g %9.3g %9.3g %9.3g %9.3g %9.3g %9.3g %9.3g %8.4f\n",
              name.c_str(), u.updates, u.accepted, u.innovation_chi2, u.linear_chi2,
              u.nonlinear_chi2, u.nonlinear_chi2_median, u.nonlinear_measurement_chi2,
              u.nonlinear_measurement_chi2_median, u.shadow_chi2, u.measurement_chi2,
              u.posterior_nonlinear, u.heading_error_rms_rad);
}

void PrintLinearity(const LinearityStudySummary& l) {
  std::printf(
      "\nlinearity probe (docs/accuracy.md): final NEES of the error e, of its linear shadow e_s "
      "(the run's noises through the Jacobians at the truth and the filter's gains) and of e - "
      "e_s, and of the parts of e - e_s propagations, placements and updates put in\n");
  std::printf("%-12s %5s %10s %10s %10s %10s %10s %10s %10s   %s\n", "pose", "runs", "e", "shadow",
              "e - e_s", "propagate", "place", "update", "place+upd", "band of e");
  for (const auto& [cam, s] : l.cameras) PrintSplit("camera " + std::to_string(cam), s);
  PrintSplit("all cameras", l.cameras_pooled);
  PrintSplit("final robot", l.robot_final);
  std::printf(
      "\nper update, means (chi2 whitened by the filter's S): innovation r, linear model at the "
      "truth r_lin = nu - H e, nonlinear part d = r - r_lin (mean, median; then whitened by the "
      "detection's C instead), the shadow's innovation, nu with C, and K d with P+ (9 dof, "
      "accepted only); rms heading error (rad)\n");
  std::printf("%-16s %6s %6s %9s %9s %9s %9s %9s %9s %9s %9s %9s %8s\n", "group", "n", "acc", "r",
              "r_lin", "d", "d med", "d|C", "d|C med", "shadow", "nu", "K d", "heading");
  for (const auto& [key, u] : l.by_camera_pass) {
    PrintUpdates("cam " + std::to_string(key.first) + " pass " + std::to_string(key.second) +
                     (key.second == 3 ? "+" : ""),
                 u);
  }
  PrintUpdates("revisit, first", l.revisit_first);
  PrintUpdates("all", l.all);
}

int RunNees(const NeesArgs& args) {
  NeesStudyOptions options;
  options.scenario = LoadScenario(args.scenario);
  std::vector<InputPath> inputs;
  for (const auto& file : options.scenario.inputs) inputs.push_back({file, "--scenario"});
  CheckOutputPath(args.out, "--out", inputs);
  CheckOutputFolderExists(args.out, "--out");
  CheckOutputPath(args.linearity_csv, "--linearity-csv", inputs);
  CheckOutputFolderExists(args.linearity_csv, "--linearity-csv");
  options.linearity_probe = args.linearity || !args.linearity_csv.empty();
  OdometryNoise& noise = options.scenario.options.odometry_noise;
  noise = noise.Scaled(args.odometry_noise_scale);
  noise.k_r *= args.heading_noise_scale;
  noise.k_drift *= args.heading_noise_scale;
  options.true_intrinsics = args.true_intrinsics;
  MappingPipelineOptions& pipeline = options.config.pipeline;
  pipeline.intrinsics_in_measurement_covariance = !args.no_intrinsics_covariance;
  pipeline.delayed_camera_placement = !args.no_delayed_placement;
  EkfOptions& ekf = options.config.ekf;
  ekf.gate_chi2 = args.gate_chi2;
  ekf.shared_error = SharedErrorModelNames().at(args.shared_error);  // CLI11 checked the name
  ekf.first_estimate_jacobians = !args.plain_jacobians;
  ekf.first_estimate_propagation = !args.plain_propagation;
  if (!args.ekf_jacobians.empty()) ekf = WithEkfJacobians(ekf, args.ekf_jacobians);

  const std::vector<NeesSeedResult> results = RunSeeds<NeesSeedResult>(
      args.seeds, args.first_seed, args.threads,
      [&](int seed) { return RunNeesSeed(options, seed); },
      [](int done, int total) {
        std::fprintf(stderr, "\rseeds %d/%d%s", done, total, done == total ? "\n" : "");
      });
  const NeesStudySummary s = SummarizeNeesStudy(results);

  std::printf(
      "%d seeds of %s, odometry noise x%g (heading x%g more)%s%s, gate %g, shared error %s, %s "
      "placement\n",
      args.seeds, args.scenario.c_str(), args.odometry_noise_scale, args.heading_noise_scale,
      args.true_intrinsics ? ", true intrinsics" : "",
      args.no_intrinsics_covariance ? ", no intrinsics term in C_w" : "", args.gate_chi2,
      args.shared_error.c_str(), args.no_delayed_placement ? "immediate" : "delayed");
  std::printf("%-12s %5s %10s %10s %10s  %s\n", "pose", "runs", "avg NEES", "band lo", "band hi",
              "inside");
  for (const auto& [cam, p] : s.cameras) PrintRow("camera " + std::to_string(cam), p);
  PrintRow("all cameras", s.cameras_pooled);
  PrintRow("final robot", s.robot_final);
  std::printf("dead reckoning (the same EKF without updates):\n");
  for (const auto& [cam, p] : s.dead_reckoning_cameras)
    PrintRow("camera " + std::to_string(cam), p);
  PrintRow("all cameras", s.dead_reckoning_cameras_pooled);
  PrintRow("final robot", s.dead_reckoning_robot_final);
  std::printf(
      "mean over seeds: camera position RMSE %.3f m (dead reckoning %.3f m), robot ATE %.3f m "
      "(odometry only %.3f m)\n"
      "measurement NEES (z vs truth with C_w, 6 expected) %.3f, gated out %.1f %%, %.1f s per "
      "seed\n",
      s.camera_position_rmse_m, s.dead_reckoning_camera_position_rmse_m, s.robot_ate_m,
      s.odometry_only_ate_m, s.measurement_nees, 100.0 * s.gated_out_fraction, s.seconds_per_seed);
  std::printf("gated out %d of %d detections in all; %d cameras placed from a cloned pose\n",
              s.gated_out, s.observations, s.delayed_placements);
  std::string linearity_json;
  if (options.linearity_probe) {
    std::vector<EkfLinearityReport> reports;
    std::vector<int> seeds;
    for (const NeesSeedResult& r : results) {
      if (!r.linearity) continue;
      reports.push_back(*r.linearity);
      seeds.push_back(r.seed);
    }
    const LinearityStudySummary l = SummarizeLinearity(reports);
    PrintLinearity(l);
    linearity_json = LinearitySummaryJson(l);
    if (!args.linearity_csv.empty()) {
      WriteFileAtomically(args.linearity_csv, LinearityUpdatesCsv(seeds, reports));
    }
  }
  if (!args.out.empty()) {
    WriteFileAtomically(args.out,
                        NeesStudyJson(args.scenario, args.seeds, args.first_seed,
                                      args.odometry_noise_scale, options, s, linearity_json));
  }
  return 0;
}

}  // namespace

void AddExperimentCommand(CLI::App& app) {
  auto* experiment = app.add_subcommand("experiment", "Reproducible experiments (docs/)");
  experiment->require_subcommand(1);
  auto args = std::make_shared<NeesArgs>();
  auto* cmd = experiment->add_subcommand(
      "nees", "EKF consistency: average NEES over seeds vs the chi-square band");
  cmd->add_option("--scenario", args->scenario, "Scenario YAML (default config/office.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->seeds, "Number of seeds (default 50)")
      ->check(CLI::Range(1, limits::kMaxSeeds));
  cmd->add_option("--first-seed", args->first_seed, "First seed (default 1)");
  cmd->add_option("--threads", args->threads, "Seeds run in parallel (default 2)")
      ->check(CLI::Range(1, limits::kMaxThreads));
  cmd->add_option("--odometry-noise-scale", args->odometry_noise_scale,
                  "Multiply k_d, k_r, k_drift of the scenario (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--heading-noise-scale", args->heading_noise_scale,
                  "Multiply k_r and k_drift once more (the heading's noise alone; default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--true-intrinsics", args->true_intrinsics,
                "Measure with the simulator's lenses instead of the calibrations");
  cmd->add_flag("--no-intrinsics-covariance", args->no_intrinsics_covariance,
                "Leave the calibration's uncertainty out of C_w");
  cmd->add_option("--gate-chi2", args->gate_chi2, "EKF gate on r^T S^-1 r (default 22.4577)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--shared-error", args->shared_error,
                  "EKF model of the calibration's shared error (default camera_bias)")
      ->check(CLI::IsMember({"per_measurement", "camera_bias", "camera_bias_in_state"}));
  cmd->add_flag("--no-delayed-placement", args->no_delayed_placement,
                "Place each camera at the end of its calibration (no robot-pose clone)");
  cmd->add_flag("--plain-jacobians", args->plain_jacobians,
                "EKF Jacobians at the latest estimates instead of the first estimates");
  cmd->add_flag("--plain-propagation", args->plain_propagation,
                "First-estimate measurement Jacobians, but the propagation's own F");
  cmd->add_option("--ekf-jacobians", args->ekf_jacobians,
                  "latest, first_estimate or truth (the ideal EKF: every Jacobian at the ground "
                  "truth); overrides --plain-jacobians and --plain-propagation")
      ->check(CLI::IsMember({"latest", "first_estimate", "truth"}));
  cmd->add_option("--out", args->out, "Write the summary as JSON");
  cmd->add_flag("--linearity", args->linearity,
                "Also run the EKF's linearity probe (the linear shadow of the error, each "
                "update's nonlinearity; docs/accuracy.md) and print its summary");
  cmd->add_option("--linearity-csv", args->linearity_csv,
                  "Write every update's linearity record as CSV (implies --linearity)");
  cmd->callback([args] { SetExitCode(RunNees(*args)); });
}

}  // namespace camnet::cli
