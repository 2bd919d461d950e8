// `camnet experiment compare --scenario config/office.yaml --seeds 20 [--odometry-noise-scale S]`:
// the filter-vs-smoother study of docs/filter_vs_smoother.md. Each seed simulates the scenario
// with the fast observation path, prepares it once (calibration, measurements), runs the EKF and
// the smoother on that preparation, and evaluates both against the simulator's truth. Prints the
// per-seed table and the means, and writes them as JSON with --out.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "camnet/commands.h"
#include "camnet/eval/chi2.h"
#include "camnet/eval/intrinsics_errors.h"
#include "camnet/eval/mean_interval.h"
#include "camnet/eval/metrics.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/smoothing.h"
#include "camnet/seed_runner.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

// Relative cost above a truth-started solve that counts as a different (worse) optimum.
constexpr double kOptimumTolerance = 1e-4;

struct CompareStudyArgs {
  std::string scenario = "config/office.yaml";
  std::string config;
  int seeds = 20;
  int first_seed = 1;
  int threads = 2;
  double odometry_noise_scale = 1.0;
  bool check_optimum = false;
  bool truth_intrinsics = false;
  std::optional<double> pixel_sigma;
  std::string out;
};

// What one back-end did on one seed.
struct BackendResult {
  double ate_m = kNaN;
  double ate_aligned_m = kNaN;
  double alignment_turn_deg = kNaN;  // |angle| of that alignment
  double max_jump_m = kNaN;
  double camera_rmse_m = kNaN;
  double camera_rmse_aligned_m = kNaN;
  double camera_orientation_rmse_deg = kNaN;
  double robot_nees = kNaN;
  // Camera NEES in each chart (eval/nees.h): [0] box-plus, [1] floor.
  std::array<std::vector<double>, 2> camera_nees;
  std::array<double, 2> camera_joint_nees = {kNaN, kNaN};  // the run's cameras at once
  int camera_joint_dof = 0;                                // 6 per camera
  // Box-plus parts: x,y (2), z (1), tilt (2), yaw (1); then the floor chart's x,y (2).
  std::array<std::vector<double>, 5> camera_nees_parts;
  double focal_rmse_px = kNaN;  // fx, fy against truth over the mapped cameras
  double principal_rmse_px = kNaN;
  double seconds = kNaN;
  bool ok = true;
};

struct SeedResult {
  int seed = 0;
  BackendResult ekf, smoother, odometry;
  std::string smoother_start;  // the start the smoother's answer came from
  std::vector<SmootherStart> starts;
  double final_cost = kNaN;        // of the smoother's answer
  double truth_start_cost = kNaN;  // --check-optimum: the same problem solved from the truth
};

void SetIntrinsicsErrors(const MapEstimate& map, const GroundTruth& truth, BackendResult* r) {
  const IntrinsicsErrors errors = ComputeIntrinsicsErrors(map, truth);
  r->focal_rmse_px = errors.focal_rmse_px;
  r->principal_rmse_px = errors.principal_point_rmse_px;
}

BackendResult Summarize(const MapMetrics& m) {
  BackendResult r;
  r.ate_m = m.robot.ate_rmse_m;
  r.ate_aligned_m = m.robot.ate_aligned_rmse_m;
  if (m.robot.alignment)
    r.alignment_turn_deg = std::abs(m.robot.alignment->theta) * 180.0 / std::numbers::pi;
  r.max_jump_m = m.robot.max_jump_m;
  r.camera_rmse_m = m.camera_position_rmse_m;
  r.camera_rmse_aligned_m = m.camera_position_rmse_aligned_m;
  r.camera_orientation_rmse_deg = m.camera_orientation_rmse_deg;
  r.robot_nees = m.robot.final_nees;
  for (const CameraMetrics& c : m.cameras) {
    r.camera_nees[0].push_back(c.nees);
    r.camera_nees[1].push_back(c.nees_floor);
    r.camera_nees_parts[0].push_back(c.nees_xy);
    r.camera_nees_parts[1].push_back(c.nees_z);
    r.camera_nees_parts[2].push_back(c.nees_tilt);
    r.camera_nees_parts[3].push_back(c.nees_yaw);
    r.camera_nees_parts[4].push_back(c.nees_floor_xy);
  }
  return r;
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --truth-intrinsics: every calibrated camera's model replaced by the simulator's (no
// calibration error, so none in the measurements either), held fixed in the smoother.
void HoldIntrinsicsAtTruth(const GroundTruth& truth, PreparedRun* prepared,
                           SmoothingOptions* smoothing) {
  for (auto& [cam, outcome] : prepared->calibrations) {
    const CameraTruth* t = truth.FindCamera(cam);
    if (t == nullptr) continue;
    outcome.result.camera = t->camera;
    outcome.result.param_std.setZero();
    outcome.result.intrinsics_covariance.setZero();
  }
  smoothing->smoother.intrinsics = SmootherIntrinsics::kFixed;
}

SeedResult RunSeed(const Scenario& scenario, const MappingConfig& config, int seed,
                   bool check_optimum, bool truth_intrinsics) {
  const Dataset dataset = RunScenario(scenario, seed).dataset;
  const GroundTruth& truth = *dataset.groundtruth;
  const MappingPipeline pipeline(config.pipeline);
  const TargetModel target = LoadTarget(dataset.target_config);
  PreparedRun prepared = pipeline.Prepare(dataset, {}, target);
  SmoothingOptions smoothing = config.smoothing;
  if (truth_intrinsics) {
    HoldIntrinsicsAtTruth(truth, &prepared, &smoothing);
    pipeline.MeasureDetections(target, &prepared);
  }

  SeedResult out;
  out.seed = seed;
  const auto ekf_start = std::chrono::steady_clock::now();
  std::unique_ptr<Estimator> ekf =
      MakeEstimator(Backend::kEkf, dataset, BackendOptions{config.ekf});
  const MappingRun ekf_run = pipeline.Filter(dataset, prepared, *ekf, "ekf");
  const double ekf_seconds = Seconds(ekf_start);
  smoothing.joint_camera_covariance = true;  // for the joint NEES
  const SmoothingRun smoothed =
      RunSmoothing(pipeline, dataset, prepared, target, smoothing, &ekf_run.results.estimate);

  out.ekf = Summarize(ComputeMapMetrics(truth, ekf_run.results.estimate, &dataset.odometry));
  out.ekf.seconds = ekf_seconds;
  const MapEstimate& ekf_map = ekf_run.results.estimate;
  std::vector<int> ekf_cams;
  for (const CameraPoseEstimate& c : ekf_map.cameras) ekf_cams.push_back(c.cam);
  const Eigen::MatrixXd ekf_joint = ekf->CamerasCovariance(ekf_cams);
  out.ekf.camera_joint_nees = {JointCameraNees(truth, ekf_map, ekf_joint),
                               JointCameraNees(truth, ekf_map, ekf_joint, PoseChart::kFloor)};
  out.ekf.camera_joint_dof = 6 * static_cast<int>(ekf_cams.size());
  SetIntrinsicsErrors(ekf_run.results.estimate, truth, &out.ekf);
  out.smoother =
      Summarize(ComputeMapMetrics(truth, smoothed.run.results.estimate, &dataset.odometry));
  out.smoother.seconds = smoothed.seconds;
  out.smoother.ok = smoothed.summary.usable && smoothed.summary.covariance_ok;
  const MapEstimate& smoothed_map = smoothed.run.results.estimate;
  out.smoother.camera_joint_nees = {
      JointCameraNees(truth, smoothed_map, smoothed.camera_joint_covariance),
      JointCameraNees(truth, smoothed_map, smoothed.camera_joint_covariance, PoseChart::kFloor)};
  out.smoother.camera_joint_dof =
      6 * static_cast<int>(smoothed.run.results.estimate.cameras.size());
  SetIntrinsicsErrors(smoothed.run.results.estimate, truth, &out.smoother);
  out.smoother_start = smoothed.chosen_start;
  out.starts = smoothed.starts;
  out.final_cost = smoothed.summary.final_cost;
  if (check_optimum) {
    const SmootherStart from_truth =
        SolveFromStart(pipeline, dataset, prepared, target, smoothing, MapEstimateFromTruth(truth));
    if (from_truth.usable) out.truth_start_cost = from_truth.final_cost;
  }
  out.odometry = Summarize(ComputeMapMetrics(truth, *ekf_run.results.dead_reckoning, nullptr));
  return out;
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n == 0 ? kNaN : s / n;
}

template <typename Field>
std::vector<double> Column(const std::vector<SeedResult>& results, Field field) {
  std::vector<double> v;
  for (const SeedResult& r : results) v.push_back(field(r));
  return v;
}

// Pooled, joint and per-seed camera NEES of one back-end in chart `chart` (the index into
// BackendResult::camera_nees), printed and put into `j` under camera_nees<key>_average ...,
// camera_joint_nees<key>, camera_nees<key>_per_seed.
template <typename Backend>
void ReportCameraNees(const char* name, int chart, const std::vector<SeedResult>& results,
                      Backend backend, nlohmann::ordered_json* j) {
  const std::string key = chart == 0 ? "" : "_floor";
  const auto cameras = [&](const SeedResult& r) { return backend(r).camera_nees[chart]; };
  const auto joint = [&](const SeedResult& r) { return backend(r).camera_joint_nees[chart]; };
  const auto joint_dof = [&](const SeedResult& r) { return backend(r).camera_joint_dof; };
  // Every camera pose against the band for that many independent 6-dof samples.
  std::vector<double> pooled;
  std::vector<double> seed_means;
  for (const SeedResult& r : results) {
    std::vector<double> finite;
    for (double x : cameras(r)) {
      if (std::isfinite(x)) finite.push_back(x);
    }
    pooled.insert(pooled.end(), finite.begin(), finite.end());
    if (!finite.empty()) seed_means.push_back(Mean(finite));
  }
  const NeesBand band = AverageNeesBand(static_cast<int>(pooled.size()), 6);
  const double avg = Mean(pooled);
  std::printf("camera NEES %-8s (%s) %8.3f over %zu camera poses, 95%% band [%.3f, %.3f]: %s\n",
              name, chart == 0 ? "box-plus" : "floor chart", avg, pooled.size(), band.lower,
              band.upper, band.Contains(avg) ? "inside" : "OUT");
  (*j)["camera_nees" + key + "_average"] = avg;
  (*j)["camera_nees" + key + "_samples"] = pooled.size();
  (*j)["camera_nees" + key + "_band"] = {band.lower, band.upper};
  (*j)["camera_nees" + key + "_inside_band"] = band.Contains(avg);
  // Each seed's cameras at once against their joint covariance: chi-square with 6n dof per
  // seed, independent between seeds, so the sum is chi-square with the summed dof.
  double joint_sum = 0.0;
  int dof = 0, joint_seeds = 0;
  for (const SeedResult& r : results) {
    if (!std::isfinite(joint(r)) || joint_dof(r) == 0) continue;
    joint_sum += joint(r);
    dof += joint_dof(r);
    ++joint_seeds;
  }
  if (dof > 0) {
    const double per_dof = joint_sum / dof;
    const NeesBand sum_band = AverageNeesBand(1, dof);
    const double lower = sum_band.lower / dof;
    const double upper = sum_band.upper / dof;
    const bool inside = sum_band.Contains(joint_sum);
    std::printf(
        "  joint (each seed's cameras at once): %.3f per dof over %d seeds (%d dof), 95%% band "
        "[%.3f, %.3f]: %s\n",
        per_dof, joint_seeds, dof, lower, upper, inside ? "inside" : "OUT");
    (*j)["camera_joint_nees" + key] = {{"per_dof", per_dof},
                                       {"seeds", joint_seeds},
                                       {"dof", dof},
                                       {"band", {lower, upper}},
                                       {"inside_band", inside}};
  }
  // The pooled band takes every camera pose as independent; one run's cameras share its drift
  // and gauge. The per-seed averages are independent: the interval on their mean holds anyway.
  if (seed_means.size() >= 2) {
    const MeanInterval seed = StudentTMeanInterval(seed_means);
    std::vector<double> sorted = seed_means;
    std::sort(sorted.begin(), sorted.end());
    const size_t n = sorted.size();
    const double median = 0.5 * (sorted[(n - 1) / 2] + sorted[n / 2]);
    std::printf(
        "  per seed: mean of %d seeds' averages %.3f, 95%% interval [%.3f, %.3f] (Student t): "
        "6 %s; median %.3f\n",
        seed.count, seed.mean, seed.lower, seed.upper, seed.Contains(6.0) ? "inside" : "OUT",
        median);
    (*j)["camera_nees" + key + "_per_seed"] = {{"seeds", seed.count},
                                               {"mean", seed.mean},
                                               {"interval", {seed.lower, seed.upper}},
                                               {"contains_6", seed.Contains(6.0)},
                                               {"median", median}};
  }
}

int RunStudy(const CompareStudyArgs& args) {
  Scenario scenario = LoadScenario(args.scenario);
  scenario.options.odometry_noise =
      scenario.options.odometry_noise.Scaled(args.odometry_noise_scale);
  if (args.pixel_sigma) scenario.options.observation.pixel_sigma = *args.pixel_sigma;
  const MappingConfig config =
      args.config.empty() ? MappingConfig{} : LoadMappingConfig(args.config);

  const std::vector<SeedResult> results =
      RunSeeds<SeedResult>(args.seeds, args.first_seed, args.threads, [&](int seed) {
        return RunSeed(scenario, config, seed, args.check_optimum, args.truth_intrinsics);
      });

  std::printf("%d seeds of %s, odometry noise x%g, corner noise %g px%s\n", args.seeds,
              args.scenario.c_str(), args.odometry_noise_scale,
              scenario.options.observation.pixel_sigma,
              args.truth_intrinsics ? ", intrinsics held at the truth" : "");
  std::printf("%5s | %8s %8s %8s | %8s %8s | %8s %8s | %7s %7s | %s\n", "seed", "ATE ekf", "smooth",
              "odom", "jump ekf", "smooth", "cam ekf", "smooth", "NEES e", "NEES s", "start");
  nlohmann::ordered_json per_seed = nlohmann::ordered_json::array();
  std::map<std::string, int> chosen_starts;  // how often each start gave the answer
  for (const SeedResult& r : results) {
    std::printf("%5d | %8.3f %8.3f %8.3f | %8.3f %8.3f | %8.3f %8.3f | %7.1f %7.1f | %s%s\n",
                r.seed, r.ekf.ate_m, r.smoother.ate_m, r.odometry.ate_m, r.ekf.max_jump_m,
                r.smoother.max_jump_m, r.ekf.camera_rmse_m, r.smoother.camera_rmse_m,
                Mean(r.ekf.camera_nees[0]), Mean(r.smoother.camera_nees[0]),
                r.smoother_start.c_str(),
                r.smoother.ok ? "" : "  (smoother solve or covariance failed)");
    ++chosen_starts[r.smoother_start];
    nlohmann::ordered_json row;
    row["seed"] = r.seed;
    for (const auto& [name, b] : {std::pair<const char*, const BackendResult*>{"ekf", &r.ekf},
                                  {"smoother", &r.smoother},
                                  {"odometry_only", &r.odometry}}) {
      row[name] = {{"robot_ate_m", b->ate_m},
                   {"robot_ate_aligned_m", b->ate_aligned_m},
                   {"camera_position_rmse_m", b->camera_rmse_m},
                   {"camera_position_rmse_aligned_m", b->camera_rmse_aligned_m},
                   {"camera_nees_mean", Mean(b->camera_nees[0])},
                   {"camera_nees_floor_mean", Mean(b->camera_nees[1])}};
      if (b != &r.odometry) {
        row[name]["camera_joint_nees"] = b->camera_joint_nees[0];
        row[name]["camera_joint_nees_floor"] = b->camera_joint_nees[1];
      }
    }
    row["smoother"]["start"] = r.smoother_start;
    row["smoother"]["final_cost"] = r.final_cost;
    if (args.check_optimum) row["smoother"]["truth_start_cost"] = r.truth_start_cost;
    for (const SmootherStart& start : r.starts) {
      row["smoother"]["start_costs"][start.name] =
          start.usable ? nlohmann::ordered_json(start.final_cost) : nlohmann::ordered_json();
    }
    per_seed.push_back(row);
  }
  std::printf("the smoother's answer came from the start:");
  for (const auto& [name, count] : chosen_starts) std::printf(" %s %d", name.c_str(), count);
  std::printf(" (of %zu seeds)\n", results.size());
  // The optimality gap: how far the answer's cost is above that of a solve from the truth.
  int above = 0;
  double max_gap = 0.0;
  if (args.check_optimum) {
    for (const SeedResult& r : results) {
      const double gap = (r.final_cost - r.truth_start_cost) / r.truth_start_cost;
      if (!std::isfinite(gap)) continue;
      max_gap = std::max(max_gap, gap);
      above += gap > kOptimumTolerance ? 1 : 0;
    }
    std::printf(
        "optimum check: the answer's cost is above the truth start's by more than %.0e on %d of "
        "%zu seeds (largest relative gap %.2e)\n",
        kOptimumTolerance, above, results.size(), max_gap);
  }

  nlohmann::ordered_json j;
  j["scenario"] = args.scenario;
  j["seeds"] = args.seeds;
  j["first_seed"] = args.first_seed;
  j["odometry_noise_scale"] = args.odometry_noise_scale;
  j["pixel_sigma"] = scenario.options.observation.pixel_sigma;
  j["truth_intrinsics"] = args.truth_intrinsics;
  j["smoother_uses_calibration_images"] = config.smoothing.use_calibration_images;
  struct Row {
    const char* key;
    const char* label;
    const char* unit;
    double (*get)(const BackendResult&);
  };
  const Row rows[] = {
      {"robot_ate_m", "robot ATE", "m", [](const BackendResult& b) { return b.ate_m; }},
      {"robot_ate_aligned_m", "  aligned (SE(2))", "m",
       [](const BackendResult& b) { return b.ate_aligned_m; }},
      {"robot_alignment_turn_deg", "  |turn of that alignment|", "deg",
       [](const BackendResult& b) { return b.alignment_turn_deg; }},
      {"robot_max_jump_m", "robot max jump", "m",
       [](const BackendResult& b) { return b.max_jump_m; }},
      {"camera_position_rmse_m", "camera position RMSE", "m",
       [](const BackendResult& b) { return b.camera_rmse_m; }},
      {"camera_position_rmse_aligned_m", "  aligned (SE(2))", "m",
       [](const BackendResult& b) { return b.camera_rmse_aligned_m; }},
      {"camera_orientation_rmse_deg", "camera orientation RMSE", "deg",
       [](const BackendResult& b) { return b.camera_orientation_rmse_deg; }},
      {"final_robot_nees", "final robot NEES (3 dof)", "",
       [](const BackendResult& b) { return b.robot_nees; }},
      {"focal_rmse_px", "fx, fy error RMSE", "px",
       [](const BackendResult& b) { return b.focal_rmse_px; }},
      {"principal_point_rmse_px", "cx, cy error RMSE", "px",
       [](const BackendResult& b) { return b.principal_rmse_px; }},
      {"run_time_s", "run time", "s", [](const BackendResult& b) { return b.seconds; }},
  };
  std::printf("\nmeans over seeds              %10s %10s %10s %9s\n", "ekf", "smoother", "odometry",
              "s/e");
  for (const Row& row : rows) {
    const double e = Mean(Column(results, [&](const SeedResult& r) { return row.get(r.ekf); }));
    const double s =
        Mean(Column(results, [&](const SeedResult& r) { return row.get(r.smoother); }));
    const double o =
        Mean(Column(results, [&](const SeedResult& r) { return row.get(r.odometry); }));
    const double per_seed_ratio = Mean(
        Column(results, [&](const SeedResult& r) { return row.get(r.smoother) / row.get(r.ekf); }));
    std::printf("%-28s %10.4f %10.4f %10.4f %9.3f  %s\n", row.label, e, s, o, s / e, row.unit);
    j["ekf"][row.key] = e;
    j["smoother"][row.key] = s;
    j["odometry_only"][row.key] = o;
    j["ratio_of_means_smoother_over_ekf"][row.key] = s / e;
    j["mean_of_ratios_smoother_over_ekf"][row.key] = per_seed_ratio;
  }
  // The three consistency tests of docs/smoother_network.md, in each chart.
  for (const char* name : {"ekf", "smoother"}) {
    const bool is_ekf = std::string(name) == "ekf";
    const auto backend = [is_ekf](const SeedResult& r) -> const BackendResult& {
      return is_ekf ? r.ekf : r.smoother;
    };
    for (int chart = 0; chart < 2; ++chart)
      ReportCameraNees(name, chart, results, backend, &j[name]);
    // Pooled over parts of the pose (CameraMetrics::nees_xy ...): mean = dof if consistent.
    static const char* kParts[] = {"xy", "z", "tilt", "yaw", "floor_xy"};
    static const int kPartDof[] = {2, 1, 2, 1, 2};
    std::printf("  parts (dof):");
    for (int p = 0; p < 5; ++p) {
      std::vector<double> part;
      for (const SeedResult& r : results) {
        const BackendResult& b = backend(r);
        part.insert(part.end(), b.camera_nees_parts[p].begin(), b.camera_nees_parts[p].end());
      }
      const double mean = Mean(part);
      std::printf(" %s %.3f (%d)", kParts[p], mean, kPartDof[p]);
      j[name]["camera_nees_parts"][kParts[p]] = mean;
    }
    std::printf("\n");
  }
  int failed = 0;
  for (const SeedResult& r : results) failed += r.smoother.ok ? 0 : 1;
  j["smoother_failed_seeds"] = failed;
  j["smoother_chosen_starts"] = chosen_starts;
  if (args.check_optimum) {
    j["optimum_check"] = {{"relative_tolerance", kOptimumTolerance},
                          {"seeds_above_truth_start", above},
                          {"largest_relative_gap", max_gap}};
  }
  j["per_seed"] = per_seed;
  if (!args.out.empty()) {
    std::ofstream file(args.out);
    file << j.dump(2) << "\n";
    if (!file) throw std::runtime_error("cannot write " + args.out);
  }
  return 0;
}

}  // namespace

void AddExperimentCompareCommand(CLI::App& experiment) {
  auto args = std::make_shared<CompareStudyArgs>();
  auto* cmd = experiment.add_subcommand(
      "compare", "Filter vs smoother over seeds: ATE, jumps, camera errors, NEES, intrinsics");
  cmd->add_option("--scenario", args->scenario, "Scenario YAML")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  cmd->add_option("--config", args->config, "Mapping config YAML (pipeline, ekf, smoother)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->seeds, "Number of seeds")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--first-seed", args->first_seed, "First seed")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Seeds run in parallel")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--odometry-noise-scale", args->odometry_noise_scale,
                  "Multiply k_d, k_r, k_drift of the scenario")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--pixel-sigma", args->pixel_sigma,
                  "Corner noise in px (default: the scenario's observation.pixel_sigma)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--check-optimum", args->check_optimum,
                "Also solve each seed's smoother problem from the ground truth, and report how "
                "often the answer's cost is above that one (a wrong basin)");
  cmd->add_flag("--truth-intrinsics", args->truth_intrinsics,
                "Give every camera the simulator's intrinsics and hold them fixed in the smoother "
                "(isolates the poses' consistency from the calibration's)");
  cmd->add_option("--out", args->out, "Write the summary as JSON");
  cmd->callback([args] { SetExitCode(RunStudy(*args)); });
}

}  // namespace camnet::cli
