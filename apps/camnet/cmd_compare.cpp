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
#include <string>

#include "camnet/commands.h"
#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/eval/metrics.h"
#include "camnet/eval/metrics_json.h"
#include "camnet/io/dataset.h"
#include "camnet/io/results.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct CompareArgs {
  std::string dataset;
  std::string out;
  std::string config;
  std::string measurements = "corners";
  std::string intrinsics = "prior";
  std::string robot_poses = "every_step";
  std::string init = "relocalized";
  std::string solver = "sparse_normal_cholesky";
  int threads = 1;
  bool quiet = false;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

SmootherOptions ToSmootherOptions(const CompareArgs& args, double pixel_sigma_px) {
  SmootherOptions options;
  options.measurements = args.measurements == "poses" ? SmootherMeasurements::kRelativePoses
                                                      : SmootherMeasurements::kCorners;
  const std::map<std::string, SmootherIntrinsics> intrinsics = {
      {"fixed", SmootherIntrinsics::kFixed},
      {"free", SmootherIntrinsics::kFree},
      {"prior", SmootherIntrinsics::kFreeWithPrior}};
  options.intrinsics = intrinsics.at(args.intrinsics);
  options.robot_poses = args.robot_poses == "keyframes" ? SmootherRobotPoses::kKeyframes
                                                        : SmootherRobotPoses::kEveryStep;
  const std::map<std::string, SmootherInitialization> init = {
      {"odometry", SmootherInitialization::kOdometry},
      {"relocalized", SmootherInitialization::kOdometryRelocalized},
      {"ekf", SmootherInitialization::kFilter}};
  options.initialization = init.at(args.init);
  const std::map<std::string, SmootherLinearSolver> solver = {
      {"sparse_normal_cholesky", SmootherLinearSolver::kSparseNormalCholesky},
      {"sparse_schur", SmootherLinearSolver::kSparseSchur},
      {"eigen_sparse", SmootherLinearSolver::kEigenSparseNormalCholesky}};
  options.linear_solver = solver.at(args.solver);
  options.num_threads = args.threads;
  options.pixel_sigma_px = pixel_sigma_px;
  options.Validate();
  return options;
}

// The smoother's answer in the pipeline's result layout: the filter pass recorded the times,
// the cameras and the innovations; the poses and covariances come from the solve.
void ReplaceWithSmoothed(const NetworkSmoother& smoother, MapEstimate* estimate) {
  std::map<std::int64_t, Pose2> smoothed;
  for (const StampedPose2& pose : smoother.Trajectory()) smoothed[pose.t_ns] = pose.pose;
  for (StampedPose2& pose : estimate->trajectory) pose.pose = smoothed.at(pose.t_ns);
  estimate->final_robot.pose = estimate->trajectory.back().pose;
  estimate->final_robot.covariance = smoother.RobotCovariance();
  for (CameraPoseEstimate& camera : estimate->cameras) {
    camera.T_world_cam = smoother.CameraPose(camera.cam);
    camera.covariance = smoother.CameraCovariance(camera.cam);
    if (camera.intrinsics) {
      camera.intrinsics->camera = smoother.Intrinsics(camera.cam);
      const IntrinsicsCovariance K = smoother.IntrinsicsCovarianceOf(camera.cam);
      if (!K.isZero(0.0)) camera.intrinsics->param_std = K.diagonal().cwiseSqrt();
    }
  }
}

// Per-camera intrinsics errors against the ground truth (px for fx, fy, cx, cy).
Json IntrinsicsErrors(const MapEstimate& estimate, const GroundTruth& truth) {
  double focal = 0.0, principal = 0.0;
  int n = 0;
  Json cameras = Json::array();
  for (const CameraPoseEstimate& camera : estimate.cameras) {
    if (!camera.intrinsics) continue;
    const auto it = std::find_if(truth.cameras.begin(), truth.cameras.end(),
                                 [&](const CameraTruth& t) { return t.cam == camera.cam; });
    if (it == truth.cameras.end()) continue;
    const IntrinsicsVector e = camera.intrinsics->camera.params - it->camera.params;
    focal += e[kIndexFx] * e[kIndexFx] + e[kIndexFy] * e[kIndexFy];
    principal += e[kIndexCx] * e[kIndexCx] + e[kIndexCy] * e[kIndexCy];
    ++n;
    cameras.push_back(
        {{"cam", camera.cam}, {"error", std::vector<double>(e.data(), e.data() + kNumIntrinsics)}});
  }
  return Json{{"focal_rmse_px", n > 0 ? std::sqrt(focal / (2 * n)) : NAN},
              {"principal_point_rmse_px", n > 0 ? std::sqrt(principal / (2 * n)) : NAN},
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
  row("robot max jump", ekf.robot.max_jump_m, smoother.robot.max_jump_m, "m");
  row("camera position RMSE", ekf.camera_position_rmse_m, smoother.camera_position_rmse_m, "m");
  row("camera orientation RMSE", ekf.camera_orientation_rmse_deg,
      smoother.camera_orientation_rmse_deg, "deg");
  row("camera NEES (mean, 6 dof)", ekf.camera_nees_mean, smoother.camera_nees_mean, "");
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
  const SmootherOptions smoother_options = ToSmootherOptions(args, dataset.pixel_sigma);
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

  const auto smoother_start = std::chrono::steady_clock::now();
  NetworkSmoother smoother(dataset.initial_pose, Mat3::Zero(), InitialTimeNs(dataset), &target,
                           smoother_options);
  for (const auto& [cam, outcome] : prepared.calibrations) {
    if (outcome.calibrated) smoother.SetIntrinsicsPrior(cam, outcome.result.intrinsics_covariance);
  }
  MappingRun smoother_run = pipeline.Filter(dataset, prepared, smoother, "smoother", progress);
  spdlog::info("smoothing {} robot poses, {} cameras", smoother.NumRobotPoses(),
               smoother.Cameras().size());
  const SmootherSummary summary = smoother.Solve();
  const double smoother_seconds = SecondsSince(smoother_start);
  if (!summary.usable) spdlog::warn("smoother: {}", summary.message);
  ReplaceWithSmoothed(smoother, &smoother_run.results.estimate);

  fs::create_directories(out);
  WriteMappingResults(out / "ekf", ekf_run.results);
  WriteMappingResults(out / "smoother", smoother_run.results);

  const GroundTruth& truth = *dataset.groundtruth;
  const MapMetrics ekf_metrics =
      ComputeMapMetrics(truth, ekf_run.results.estimate, &dataset.odometry);
  const MapMetrics smoother_metrics =
      ComputeMapMetrics(truth, smoother_run.results.estimate, &dataset.odometry);

  Json ekf_json = Json::parse(MapMetricsJson(ekf_metrics));
  ekf_json["run_time_s"] = ekf_seconds;
  ekf_json["intrinsics"] = IntrinsicsErrors(ekf_run.results.estimate, truth);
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
  smoother_json["intrinsics"] = IntrinsicsErrors(smoother_run.results.estimate, truth);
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

  std::printf("compare: %s, %zu odometry records, %zu measurements, %d cameras mapped\n",
              dataset.name.c_str(), dataset.odometry.size(), prepared.measurements.size(),
              summary.num_cameras);
  std::printf(
      "smoother: %d robot poses, %d corner + %d pose residuals, %d iterations, "
      "solve %.2f s, covariance %.2f s%s\n",
      summary.num_robot_poses, summary.num_corner_residuals, summary.num_pose_residuals,
      summary.iterations, summary.solve_seconds, summary.covariance_seconds,
      summary.covariance_ok ? "" : " (covariance FAILED)");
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
  cmd->add_option("--config", args->config, "Mapping config YAML (pipeline and EKF sections)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--measurements", args->measurements,
                  "Smoother residuals: corners (reprojection) or poses (6-DOF pose graph)")
      ->check(CLI::IsMember({"corners", "poses"}))
      ->capture_default_str();
  cmd->add_option("--intrinsics", args->intrinsics,
                  "Smoother intrinsics: fixed, free, or prior (free with the calibration's prior)")
      ->check(CLI::IsMember({"fixed", "free", "prior"}))
      ->capture_default_str();
  cmd->add_option("--robot-poses", args->robot_poses, "every_step or keyframes")
      ->check(CLI::IsMember({"every_step", "keyframes"}))
      ->capture_default_str();
  cmd->add_option("--init", args->init,
                  "Smoother initialization: odometry, relocalized (odometry reset at each "
                  "detection) or ekf")
      ->check(CLI::IsMember({"odometry", "relocalized", "ekf"}))
      ->capture_default_str();
  cmd->add_option("--solver", args->solver, "sparse_normal_cholesky, sparse_schur, eigen_sparse")
      ->check(CLI::IsMember({"sparse_normal_cholesky", "sparse_schur", "eigen_sparse"}))
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads for the smoother")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args] { SetExitCode(RunCompare(*args)); });
}

}  // namespace camnet::cli
