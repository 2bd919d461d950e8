// `camnet compare`: the EKF and the smoother on the same calibrated data. One preparation of
// the dataset (detections, per-camera calibration, relative-pose measurements) feeds both
// back-ends through the mapping pipeline; the smoother then solves the whole run. Writes both
// results folders, metrics.json with the two maps' metrics side by side (plus run times and
// intrinsics errors), and prints a table.

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "camnet/commands.h"
#include "camnet/core/limits.h"
#include "camnet/eval/metrics.h"
#include "camnet/experiment/compare_report.h"
#include "camnet/io/atomic_file.h"
#include "camnet/io/dataset.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/results_folder.h"
#include "camnet/pipeline/run_mapping.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;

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
  CheckResultsFolderPath(out, {{args.dataset, "--dataset"}, {args.config, "--config"}});
  spdlog::info("reading {}", dataset_dir.string());
  const Dataset dataset = ReadDataset(dataset_dir);
  if (!dataset.groundtruth) {
    spdlog::error("{} has no ground truth: nothing to compare against", dataset_dir.string());
    return 1;
  }
  SessionOptions options;
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  options.config.smoothing = ToSmoothingOptions(args, options.config.smoothing);
  const PipelineProgress progress = [&](std::string_view stage, std::size_t done,
                                        std::size_t total) {
    if (args.quiet || total == 0) return;
    if (done == total || done % std::max<std::size_t>(1, total / 20) == 0) {
      std::fprintf(stderr, "\r%-10s %5.1f%%", std::string(stage).c_str(), 100.0 * done / total);
      if (done == total) std::fprintf(stderr, "\n");
    }
  };
  const MappingOutcome outcome = RunMapping(dataset, dataset_dir, options, true, progress);
  const SmoothingRun& smoothed = *outcome.session.smoother;
  const SmootherSummary& summary = smoothed.summary;
  if (!summary.usable) spdlog::warn("smoother: {}", summary.message);
  if (!summary.initialization_warning.empty()) spdlog::warn("{}", summary.initialization_warning);
  spdlog::debug("smoother, Ceres' report of the main solve:\n{}", summary.ceres_report);

  const CompareReport report = MakeCompareReport(dataset, outcome);
  ReplaceFolder(out, [&](const fs::path& staging) {
    WriteResults(staging, {Backend::kEkf, Backend::kSmoother}, outcome.session);
    WriteFileAtomically(staging / "metrics.json",
                        CompareReportJson(dataset, outcome, options.config.smoothing, report));
  });
  const fs::path metrics_path = out / "metrics.json";

  std::printf(
      "compare: %s, %zu odometry records, %zu measurements after calibration (ekf), %d for "
      "the smoother, %d cameras mapped\n",
      dataset.name.c_str(), dataset.odometry.size(), outcome.session.prepared.measurements.size(),
      smoothed.num_measurements, summary.num_cameras);
  std::printf(
      "smoother: %d robot poses, %d corner + %d pose residuals, %d iterations, "
      "solve %.2f s, covariance %.2f s%s\n",
      summary.num_robot_poses, summary.num_corner_residuals, summary.num_pose_residuals,
      summary.iterations, summary.solve_seconds, summary.covariance_seconds,
      summary.covariance_ok ? "" : " (covariance FAILED)");
  std::istringstream start_lines(DescribeStarts(smoothed));
  for (std::string line; std::getline(start_lines, line);) std::printf("  %s\n", line.c_str());
  PrintTable(report.ekf, report.smoother, report.ekf_seconds, report.smoother_seconds);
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
  cmd->add_option("--threads", args->threads, "Threads for the smoother, 1 to 256 (default 1)")
      ->check(CLI::Range(1, limits::kMaxThreads));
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
