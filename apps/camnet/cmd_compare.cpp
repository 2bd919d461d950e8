// `camnet compare`: the EKF and the smoother on the same calibrated data. One preparation of
// the dataset (detections, per-camera calibration, relative-pose measurements) feeds both
// back-ends through the mapping pipeline; the smoother then solves the whole run. Writes both
// results folders, metrics.json with the two maps' metrics side by side (plus run times and
// intrinsics errors), and prints a table.

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "camnet/commands.h"
#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/eval/intrinsics_errors.h"
#include "camnet/eval/metrics.h"
#include "camnet/eval/metrics_json.h"
#include "camnet/io/dataset.h"
#include "camnet/io/g2o.h"
#include "camnet/io/results.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/pipeline/network_graph.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/smoothing.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct CompareArgs {
  std::string dataset;
  std::string out;
  std::string config;
  // Empty: the config's `smoother:` section (or its defaults) decides.
  std::string measurements;
  std::string intrinsics;
  std::string robot_poses;
  std::string init;
  std::string solver;
  int threads = 0;
  bool no_calibration_images = false;
  bool single_start = false;
  bool quiet = false;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <typename Enum>
void Override(const std::string& value, const std::map<std::string, Enum>& names, Enum* field) {
  if (!value.empty()) *field = names.at(value);  // CLI11 checked membership
}

SmoothingOptions ToSmoothingOptions(const CompareArgs& args, SmoothingOptions options) {
  SmootherOptions& s = options.smoother;
  Override(args.measurements, SmootherMeasurementNames(), &s.measurements);
  Override(args.intrinsics, SmootherIntrinsicsNames(), &s.intrinsics);
  Override(args.robot_poses, SmootherRobotPoseNames(), &s.robot_poses);
  Override(args.init, SmootherInitializationNames(), &s.initialization);
  Override(args.solver, SmootherSolverNames(), &s.linear_solver);
  if (args.threads > 0) s.num_threads = args.threads;
  if (args.no_calibration_images) options.use_calibration_images = false;
  if (args.single_start) options.alternative_starts = false;
  options.Validate();
  return options;
}

// The intrinsics errors against the ground truth as JSON (px for fx, fy, cx, cy).
Json IntrinsicsErrorsJson(const MapEstimate& estimate, const GroundTruth& truth) {
  const IntrinsicsErrors errors = ComputeIntrinsicsErrors(estimate, truth);
  Json cameras = Json::array();
  for (const CameraIntrinsicsError& c : errors.cameras) {
    cameras.push_back(
        {{"cam", c.cam},
         {"error", std::vector<double>(c.error.data(), c.error.data() + kNumIntrinsics)}});
  }
  return Json{{"focal_rmse_px", errors.focal_rmse_px},
              {"principal_point_rmse_px", errors.principal_point_rmse_px},
              {"cameras", cameras}};
}

void PrintTable(const MapMetrics& ekf, const MapMetrics& smoother, double ekf_seconds,
                double smoother_seconds) {
  const auto row = [](const char* what, double a, double b, const char* unit) {
    const double ratio = a != 0.0 ? b / a : NAN;
    std::printf("  %-28s %12.4f %12.4f %9.3f  %s\n", what, a, b, ratio, unit);
  };
  std::printf("  %-28s %12s %12s %9s\n", "", "ekf", "smoother", "ratio");
  row("robot ATE", ekf.robot.ate_rmse_m, smoother.robot.ate_rmse_m, "m");
  row("  aligned (SE(2))", ekf.robot.ate_aligned_rmse_m, smoother.robot.ate_aligned_rmse_m, "m");
  row("robot max jump", ekf.robot.max_jump_m, smoother.robot.max_jump_m, "m");
  row("camera position RMSE", ekf.camera_position_rmse_m, smoother.camera_position_rmse_m, "m");
  row("  aligned (SE(2))", ekf.camera_position_rmse_aligned_m,
      smoother.camera_position_rmse_aligned_m, "m");
  row("camera orientation RMSE", ekf.camera_orientation_rmse_deg,
      smoother.camera_orientation_rmse_deg, "deg");
  row("camera NEES (mean, 6 dof)", ekf.camera_nees_mean, smoother.camera_nees_mean, "");
  row("  the same, floor chart", ekf.camera_nees_floor_mean, smoother.camera_nees_floor_mean, "");
  row("final robot NEES (3 dof)", ekf.robot.final_nees, smoother.robot.final_nees, "");
  row("run time", ekf_seconds, smoother_seconds, "s");
}

int RunCompare(const CompareArgs& args) {
  const fs::path dataset_dir(args.dataset);
  const fs::path out(args.out);
  spdlog::info("reading {}", dataset_dir.string());
  const Dataset dataset = ReadDataset(dataset_dir);
  if (!dataset.groundtruth) {
    spdlog::error("{} has no ground truth: nothing to compare against", dataset_dir.string());
    return 1;
  }
  const TargetModel target = LoadTarget(dataset.target_config);
  const MappingConfig config =
      args.config.empty() ? MappingConfig{} : LoadMappingConfig(args.config);
  const SmoothingOptions smoothing = ToSmoothingOptions(args, config.smoothing);
  const MappingPipeline pipeline(config.pipeline);
  const PipelineProgress progress = [&](std::string_view stage, std::size_t done,
                                        std::size_t total) {
    if (args.quiet || total == 0) return;
    if (done == total || done % std::max<std::size_t>(1, total / 20) == 0) {
      std::fprintf(stderr, "\r%-10s %5.1f%%", std::string(stage).c_str(), 100.0 * done / total);
      if (done == total) std::fprintf(stderr, "\n");
    }
  };

  const auto prepare_start = std::chrono::steady_clock::now();
  const PreparedRun prepared = pipeline.Prepare(dataset, dataset_dir, target, progress);
  const double prepare_seconds = SecondsSince(prepare_start);

  const auto ekf_start = std::chrono::steady_clock::now();
  std::unique_ptr<Estimator> ekf =
      MakeEstimator(Backend::kEkf, dataset, BackendOptions{config.ekf});
  MappingRun ekf_run = pipeline.Filter(dataset, prepared, *ekf, "ekf", progress);
  const double ekf_seconds = SecondsSince(ekf_start);

  const SmoothingRun smoothed = RunSmoothing(pipeline, dataset, prepared, target, smoothing,
                                             &ekf_run.results.estimate, progress);
  const SmootherSummary& summary = smoothed.summary;
  const double smoother_seconds = smoothed.seconds;
  if (!summary.usable) spdlog::warn("smoother: {}", summary.message);
  spdlog::debug("smoother, Ceres' report of the main solve:\n{}", summary.ceres_report);
  const MappingRun& smoother_run = smoothed.run;

  fs::create_directories(out);
  WriteMappingResults(out / "ekf", ekf_run.results);
  WriteMappingResults(out / "smoother", smoother_run.results);
  WriteNetworkGraph(out / "ekf" / "graph.g2o", ekf_run.results.estimate, dataset,
                    prepared.measurements);
  WriteNetworkGraph(out / "smoother" / "graph.g2o", smoother_run.results.estimate, dataset,
                    smoothed.measurements);

  const GroundTruth& truth = *dataset.groundtruth;
  const MapMetrics ekf_metrics =
      ComputeMapMetrics(truth, ekf_run.results.estimate, &dataset.odometry);
  const MapMetrics smoother_metrics =
      ComputeMapMetrics(truth, smoother_run.results.estimate, &dataset.odometry);

  Json ekf_json = Json::parse(MapMetricsJson(ekf_metrics));
  ekf_json["run_time_s"] = ekf_seconds;
  ekf_json["intrinsics"] = IntrinsicsErrorsJson(ekf_run.results.estimate, truth);
  Json smoother_json = Json::parse(MapMetricsJson(smoother_metrics));
  smoother_json["run_time_s"] = smoother_seconds;
  smoother_json["solve_time_s"] = summary.solve_seconds;
  smoother_json["covariance_time_s"] = summary.covariance_seconds;
  smoother_json["iterations"] = summary.iterations;
  smoother_json["converged"] = summary.usable;
  smoother_json["covariance_ok"] = summary.covariance_ok;
  smoother_json["num_robot_poses"] = summary.num_robot_poses;
  smoother_json["num_corner_residuals"] = summary.num_corner_residuals;
  smoother_json["num_pose_residuals"] = summary.num_pose_residuals;
  smoother_json["num_measurements"] = smoothed.num_measurements;
  smoother_json["uses_calibration_images"] = smoothing.use_calibration_images;
  Json starts = Json::array();
  for (const SmootherStart& start : smoothed.starts) {
    starts.push_back({{"name", start.name},
                      {"usable", start.usable},
                      {"final_cost", start.final_cost},
                      {"iterations", start.iterations},
                      {"message", start.message}});
  }
  smoother_json["starts"] = starts;
  smoother_json["chosen_start"] = smoothed.chosen_start;
  smoother_json["intrinsics"] = IntrinsicsErrorsJson(smoother_run.results.estimate, truth);
  const auto ratio = [](double a, double b) { return a != 0.0 ? b / a : NAN; };
  Json document{
      {"format", "camnet-compare"},
      {"version", 1},
      {"dataset", dataset.name},
      {"prepare_time_s", prepare_seconds},
      {"robot_max_jump_definition",
       "max over odometry steps k of |p_k - position of (pose_{k-1} o odometry_k)| (m)"},
      {"ekf", ekf_json},
      {"smoother", smoother_json},
      {"ratios_smoother_over_ekf",
       {{"robot_ate_m", ratio(ekf_metrics.robot.ate_rmse_m, smoother_metrics.robot.ate_rmse_m)},
        {"robot_max_jump_m",
         ratio(ekf_metrics.robot.max_jump_m, smoother_metrics.robot.max_jump_m)},
        {"camera_position_rmse_m",
         ratio(ekf_metrics.camera_position_rmse_m, smoother_metrics.camera_position_rmse_m)},
        {"camera_orientation_rmse_deg", ratio(ekf_metrics.camera_orientation_rmse_deg,
                                              smoother_metrics.camera_orientation_rmse_deg)}}}};
  const fs::path metrics_path = out / "metrics.json";
  {
    const fs::path tmp = metrics_path.string() + ".tmp";
    std::ofstream file(tmp);
    file << document.dump(2) << "\n";
    file.close();
    if (!file) throw std::runtime_error("cannot write " + tmp.string());
    fs::rename(tmp, metrics_path);
  }

  std::printf(
      "compare: %s, %zu odometry records, %zu measurements after calibration (ekf), %d for "
      "the smoother, %d cameras mapped\n",
      dataset.name.c_str(), dataset.odometry.size(), prepared.measurements.size(),
      smoothed.num_measurements, summary.num_cameras);
  std::printf(
      "smoother: %d robot poses, %d corner + %d pose residuals, %d iterations, "
      "solve %.2f s, covariance %.2f s%s\n",
      summary.num_robot_poses, summary.num_corner_residuals, summary.num_pose_residuals,
      summary.iterations, summary.solve_seconds, summary.covariance_seconds,
      summary.covariance_ok ? "" : " (covariance FAILED)");
  std::istringstream start_lines(DescribeStarts(smoothed));
  for (std::string line; std::getline(start_lines, line);) std::printf("  %s\n", line.c_str());
  PrintTable(ekf_metrics, smoother_metrics, ekf_seconds, smoother_seconds);
  std::printf("wrote %s\n", metrics_path.string().c_str());
  return summary.usable ? 0 : 2;
}

}  // namespace

void AddCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand(
      "compare",
      "Run the EKF and the smoother on the same dataset and compare them with the "
      "ground truth (metrics.json + table)");
  cmd->add_option("--dataset", args->dataset, "Dataset folder (with ground truth)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Output folder: ekf/, smoother/, metrics.json")->required();
  cmd->add_option("--config", args->config,
                  "Mapping config YAML (pipeline, ekf and smoother sections); the options below "
                  "override its smoother section (defaults: corners, free intrinsics, every "
                  "step, relocalized, sparse_normal_cholesky)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--measurements", args->measurements,
                  "Smoother residuals: corners (reprojection) or poses (6-DOF pose graph)")
      ->check(CLI::IsMember({"corners", "poses"}));
  cmd->add_option("--intrinsics", args->intrinsics,
                  "Smoother intrinsics: fixed, free, or prior (free with the calibration's prior)")
      ->check(CLI::IsMember({"fixed", "free", "prior"}));
  cmd->add_option("--robot-poses", args->robot_poses, "every_step or keyframes")
      ->check(CLI::IsMember({"every_step", "keyframes"}));
  cmd->add_option("--init", args->init,
                  "Smoother initialization: odometry, relocalized (odometry reset at each "
                  "detection) or ekf")
      ->check(CLI::IsMember({"odometry", "relocalized", "ekf"}));
  cmd->add_option("--solver", args->solver, "sparse_normal_cholesky, sparse_schur, eigen_sparse")
      ->check(CLI::IsMember({"sparse_normal_cholesky", "sparse_schur", "eigen_sparse"}));
  cmd->add_option("--threads", args->threads, "Threads for the smoother (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-calibration-images", args->no_calibration_images,
                "Feed the smoother only the detections after each camera's calibration, as the "
                "EKF gets them (default: also the calibration images)");
  cmd->add_flag("--single-start", args->single_start,
                "Solve the smoother from its own initialization only (default: also from the "
                "EKF's map and its chordal re-initialization, keeping the lowest cost)");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args] { SetExitCode(RunCompare(*args)); });
}

}  // namespace camnet::cli
