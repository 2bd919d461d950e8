// `camnet experiment nees --scenario config/office.yaml --seeds 50`: the consistency experiment
// of docs/ekf_consistency.md. Each seed simulates the scenario with the fast observation path,
// runs the mapping pipeline with the EKF and evaluates it against the simulator's truth; the
// average NEES of every camera pose (6 dof) and of the final robot pose (3 dof) over the seeds
// is compared with the two-sided chi-square band for that many runs. Seeds run on --threads
// workers. Options isolate the causes of inconsistency: scaled odometry noise, the true lenses
// instead of the calibrations, no intrinsics term in C_w, another gate.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "camnet/commands.h"
#include "camnet/eval/chi2.h"
#include "camnet/eval/metrics.h"
#include "camnet/eval/nees.h"
#include "camnet/geometry/pose3.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/seed_runner.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

struct NeesArgs {
  std::string scenario = "config/office.yaml";
  int seeds = 50;
  int first_seed = 1;
  int threads = 2;
  double odometry_noise_scale = 1.0;
  bool true_intrinsics = false;
  bool no_intrinsics_covariance = false;
  double gate_chi2 = EkfOptions{}.gate_chi2;
  std::string shared_error = "camera_bias";
  bool no_delayed_placement = false;
  bool plain_jacobians = false;
  bool plain_propagation = false;
  std::string out;
};

struct SeedResult {
  int seed = 0;
  std::map<int, double> camera_nees;
  double robot_nees = kNaN;
  double camera_rmse_m = kNaN;
  double ate_m = kNaN;
  double dr_ate_m = kNaN;
  double dr_camera_rmse_m = kNaN;
  double measurement_nees = kNaN;  // mean over the run's measurements of z vs truth with C_w
  int accepted = 0;
  int rejected = 0;
  int delayed_placements = 0;
  double seconds = 0.0;
};

SharedErrorModel ParseSharedError(const std::string& name) {
  if (name == "per_measurement") return SharedErrorModel::kPerMeasurement;
  if (name == "camera_bias_in_state") return SharedErrorModel::kCameraBiasInState;
  return SharedErrorModel::kCameraBias;
}

SeedResult RunSeed(const Scenario& scenario, const NeesArgs& args, int seed) {
  const auto start = std::chrono::steady_clock::now();
  const Dataset dataset = RunScenario(scenario, seed).dataset;
  MappingPipelineOptions options;
  options.intrinsics_in_measurement_covariance = !args.no_intrinsics_covariance;
  options.delayed_camera_placement = !args.no_delayed_placement;
  const MappingPipeline pipeline(options);
  const TargetModel target = LoadTarget(dataset.target_config);
  PreparedRun prepared = pipeline.Prepare(dataset, {}, target);
  if (args.true_intrinsics) {
    for (const CameraTruth& t : dataset.groundtruth->cameras) {
      auto it = prepared.calibrations.find(t.cam);
      if (it == prepared.calibrations.end()) continue;
      it->second.result.camera = t.camera;
      it->second.result.intrinsics_covariance.setZero();
    }
    pipeline.MeasureDetections(target, &prepared);
  }
  BackendOptions backend;
  backend.ekf.gate_chi2 = args.gate_chi2;
  backend.ekf.shared_error = ParseSharedError(args.shared_error);
  backend.ekf.first_estimate_jacobians = !args.plain_jacobians;
  backend.ekf.first_estimate_propagation = !args.plain_propagation;
  std::unique_ptr<Estimator> ekf = MakeEstimator(Backend::kEkf, dataset, backend);
  const MappingRun run = pipeline.Filter(dataset, prepared, *ekf, "ekf");
  const Evaluation e = Evaluate(dataset, run.results);

  SeedResult r;
  r.seed = seed;
  for (const CameraMetrics& c : e.estimate.cameras) r.camera_nees[c.cam] = c.nees;
  r.robot_nees = e.estimate.robot.final_nees;
  r.camera_rmse_m = e.estimate.camera_position_rmse_m;
  r.ate_m = e.estimate.robot.ate_rmse_m;
  r.dr_ate_m = e.dead_reckoning->robot.ate_rmse_m;
  r.dr_camera_rmse_m = e.dead_reckoning->camera_position_rmse_m;
  r.accepted = run.statistics.num_accepted;
  r.rejected = run.statistics.num_rejected;
  r.delayed_placements = run.statistics.num_delayed_placements;
  std::map<int, Pose3> T_world_cam;
  for (const CameraTruth& t : dataset.groundtruth->cameras) T_world_cam[t.cam] = t.T_world_cam;
  double sum = 0.0;
  for (const RelativePoseMeasurement& z : prepared.measurements) {
    const Pose2 robot = *TruthAt(dataset.groundtruth->robot, z.t_ns);
    sum +=
        Nees(BoxMinus(z.T_cam_robot, Inverse(T_world_cam.at(z.cam)) * Lift(robot)), z.covariance);
  }
  if (!prepared.measurements.empty()) r.measurement_nees = sum / prepared.measurements.size();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? kNaN : s / v.size();
}

int RunNees(const NeesArgs& args) {
  Scenario scenario = LoadScenario(args.scenario);
  scenario.options.odometry_noise =
      scenario.options.odometry_noise.Scaled(args.odometry_noise_scale);

  const std::vector<SeedResult> results =
      RunSeeds<SeedResult>(args.seeds, args.first_seed, args.threads,
                           [&](int seed) { return RunSeed(scenario, args, seed); });

  nlohmann::json j;
  j["scenario"] = args.scenario;
  j["seeds"] = args.seeds;
  j["first_seed"] = args.first_seed;
  j["odometry_noise_scale"] = args.odometry_noise_scale;
  j["true_intrinsics"] = args.true_intrinsics;
  j["intrinsics_in_measurement_covariance"] = !args.no_intrinsics_covariance;
  j["gate_chi2"] = args.gate_chi2;
  j["shared_error"] = args.shared_error;
  j["delayed_camera_placement"] = !args.no_delayed_placement;
  j["first_estimate_jacobians"] = !args.plain_jacobians;
  j["first_estimate_propagation"] = !args.plain_propagation;
  std::printf("%d seeds of %s, odometry noise x%g%s%s, gate %g, shared error %s, %s placement\n",
              args.seeds, args.scenario.c_str(), args.odometry_noise_scale,
              args.true_intrinsics ? ", true intrinsics" : "",
              args.no_intrinsics_covariance ? ", no intrinsics term in C_w" : "", args.gate_chi2,
              args.shared_error.c_str(), args.no_delayed_placement ? "immediate" : "delayed");
  std::printf("%-12s %5s %10s %10s %10s  %s\n", "pose", "runs", "avg NEES", "band lo", "band hi",
              "inside");
  std::map<int, std::vector<double>> per_camera;
  std::vector<double> robot;
  std::vector<double> pooled;
  for (const SeedResult& r : results) {
    for (const auto& [cam, nees] : r.camera_nees) {
      if (std::isfinite(nees)) {
        per_camera[cam].push_back(nees);
        pooled.push_back(nees);
      }
    }
    if (std::isfinite(r.robot_nees)) robot.push_back(r.robot_nees);
  }
  auto row = [&](const std::string& name, const std::vector<double>& v, int dof) {
    const NeesBand band = AverageNeesBand(static_cast<int>(v.size()), dof);
    const double avg = Mean(v);
    std::printf("%-12s %5zu %10.3f %10.3f %10.3f  %s\n", name.c_str(), v.size(), avg, band.lower,
                band.upper, band.Contains(avg) ? "yes" : "NO");
    nlohmann::json o;
    o["runs"] = v.size();
    o["dof"] = dof;
    o["average_nees"] = avg;
    o["band"] = {band.lower, band.upper};
    o["inside"] = band.Contains(avg);
    return o;
  };
  for (const auto& [cam, v] : per_camera)
    j["cameras"][std::to_string(cam)] = row("camera " + std::to_string(cam), v, 6);
  j["cameras_pooled"] = row("all cameras", pooled, 6);
  j["robot_final"] = row("final robot", robot, 3);

  std::vector<double> cam_rmse, ate, dr_ate, dr_cam, z_nees, rejected_fraction, seconds;
  int total_accepted = 0;
  int total_rejected = 0;
  int total_delayed = 0;
  for (const SeedResult& r : results) {
    total_accepted += r.accepted;
    total_rejected += r.rejected;
    total_delayed += r.delayed_placements;
  }
  for (const SeedResult& r : results) {
    cam_rmse.push_back(r.camera_rmse_m);
    ate.push_back(r.ate_m);
    dr_ate.push_back(r.dr_ate_m);
    dr_cam.push_back(r.dr_camera_rmse_m);
    z_nees.push_back(r.measurement_nees);
    rejected_fraction.push_back(static_cast<double>(r.rejected) /
                                std::max(1, r.accepted + r.rejected));
    seconds.push_back(r.seconds);
  }
  std::printf(
      "mean over seeds: camera position RMSE %.3f m (dead reckoning %.3f m), robot ATE %.3f m "
      "(odometry only %.3f m)\n"
      "measurement NEES (z vs truth with C_w, 6 expected) %.3f, gated out %.1f %%, %.1f s per "
      "seed\n",
      Mean(cam_rmse), Mean(dr_cam), Mean(ate), Mean(dr_ate), Mean(z_nees),
      100.0 * Mean(rejected_fraction), Mean(seconds));
  std::printf("gated out %d of %d detections in all; %d cameras placed from a cloned pose\n",
              total_rejected, total_accepted + total_rejected, total_delayed);
  j["gated_out"] = total_rejected;
  j["observations"] = total_accepted + total_rejected;
  j["delayed_placements"] = total_delayed;
  j["camera_position_rmse_m"] = Mean(cam_rmse);
  j["dead_reckoning_camera_position_rmse_m"] = Mean(dr_cam);
  j["robot_ate_m"] = Mean(ate);
  j["odometry_only_ate_m"] = Mean(dr_ate);
  j["measurement_nees"] = Mean(z_nees);
  j["gated_out_fraction"] = Mean(rejected_fraction);
  j["seconds_per_seed"] = Mean(seconds);
  if (!args.out.empty()) std::ofstream(args.out) << j.dump(2) << "\n";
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
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--first-seed", args->first_seed, "First seed (default 1)");
  cmd->add_option("--threads", args->threads, "Seeds run in parallel (default 2)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--odometry-noise-scale", args->odometry_noise_scale,
                  "Multiply k_d, k_r, k_drift of the scenario (default 1)")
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
  cmd->add_option("--out", args->out, "Write the summary as JSON");
  cmd->callback([args] { SetExitCode(RunNees(*args)); });
}

}  // namespace camnet::cli
