// `camnet map --dataset DIR --backend ekf --out DIR [--config FILE]`: the mapping pipeline of
// camnet/pipeline/mapping_pipeline.h on a recorded or simulated dataset, with progress on
// stderr and a summary on stdout. Writes the results folder of camnet/io/results.h; with
// several back-ends (a comma-separated list) each gets its own sub-folder DIR/<backend>.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "camnet/commands.h"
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

struct MapArgs {
  std::string dataset;
  std::string out;
  std::string backend = "ekf";
  std::string config;
  bool quiet = false;
};

void PrintSummary(const PreparedRun& prepared, const std::string& backend, const MappingRun& run) {
  const FilterStatistics& s = run.statistics;
  std::cout << "backend " << backend << ": " << s.num_cameras_added << " camera(s) mapped, "
            << s.num_observations << " detection(s) used (" << s.num_accepted << " accepted, "
            << s.num_rejected << " gated out), " << s.num_odometry << " odometry records, "
            << s.seconds << " s\n";
  for (const auto& [cam, why] : s.failed_cameras) {
    std::cout << "  camera " << cam << " not mapped: " << why << "\n";
  }
  if (s.num_dropped_for_gap > 0) {
    std::cout << "  " << s.num_dropped_for_gap
              << " detection(s) dropped: too far after their odometry record\n";
  }
  const Pose2& p = run.results.estimate.final_robot.pose;
  std::cout << "  final robot pose (" << p.x << ", " << p.y << ", " << p.theta << ")\n";
  (void)prepared;
}

void PrintSmootherSummary(const SmoothingRun& smoothed) {
  const SmootherSummary& s = smoothed.summary;
  std::cout << "backend smoother: " << s.num_cameras << " camera(s), " << s.num_robot_poses
            << " robot poses, " << smoothed.num_measurements << " detection(s) ("
            << s.num_corner_residuals << " corner + " << s.num_pose_residuals
            << " pose residuals), " << s.iterations << " iterations, solve " << s.solve_seconds
            << " s, covariance " << s.covariance_seconds << " s"
            << (s.covariance_ok ? "" : " (covariance FAILED)") << "\n";
  if (!s.usable) std::cout << "  the solve did not finish: " << s.message << "\n";
  std::istringstream starts(DescribeStarts(smoothed));
  for (std::string line; std::getline(starts, line);) std::cout << "  " << line << "\n";
  spdlog::debug("smoother, Ceres' report of the main solve:\n{}", s.ceres_report);
  const Pose2& p = smoothed.run.results.estimate.final_robot.pose;
  std::cout << "  final robot pose (" << p.x << ", " << p.y << ", " << p.theta << ")\n";
}

int RunMap(const MapArgs& args) {
  const std::vector<Backend> backends = ParseBackendList(args.backend);
  const fs::path dataset_dir(args.dataset);
  const Dataset dataset = ReadDataset(dataset_dir);
  const MappingConfig config =
      args.config.empty() ? MappingConfig{} : LoadMappingConfig(args.config);
  const TargetModel target = LoadTarget(dataset.target_config);
  const MappingPipeline pipeline(config.pipeline);
  const PipelineProgress progress = [&](std::string_view stage, std::size_t done,
                                        std::size_t total) {
    if (args.quiet || total == 0) return;
    if (done == total || done % std::max<std::size_t>(1, total / 50) == 0) {
      std::fprintf(stderr, "\r%-10s %5.1f%% (%zu/%zu)", std::string(stage).c_str(),
                   100.0 * done / total, done, total);
      if (done == total) std::fprintf(stderr, "\n");
    }
  };

  const PreparedRun prepared = pipeline.Prepare(dataset, dataset_dir, target, progress);
  std::cout << "dataset '" << dataset.name << "': " << prepared.detections.size()
            << " image(s) with detections";
  if (prepared.num_images_detected > 0) {
    std::cout << " from " << prepared.num_images_detected << " detected image(s)";
  }
  std::cout << "\n";
  for (const auto& [cam, c] : prepared.calibrations) {
    std::cout << "  camera " << cam << ": " << (c.calibrated ? "" : "NOT calibrated: ") << c.message
              << "\n";
  }
  std::cout << "  " << prepared.measurements.size() << " relative-pose measurement(s), "
            << prepared.num_pose_failures << " detection(s) without a pose, "
            << prepared.num_before_calibration << " before their camera's calibration ("
            << prepared.detect_seconds + prepared.calibrate_seconds + prepared.measure_seconds
            << " s)\n";

  const BackendOptions backend_options{config.ekf};
  // The smoother also starts from the filter's map (SmoothingOptions::alternative_starts); the
  // filter pass takes milliseconds.
  std::optional<MappingRun> filter_run;
  if (std::find(backends.begin(), backends.end(), Backend::kSmoother) != backends.end()) {
    std::unique_ptr<Estimator> filter = MakeEstimator(Backend::kEkf, dataset, backend_options);
    filter_run = pipeline.Filter(dataset, prepared, *filter, "ekf");
  }
  int exit_code = 0;
  for (Backend backend : backends) {
    const std::string name = BackendName(backend);
    const fs::path out = backends.size() == 1 ? fs::path(args.out) : fs::path(args.out) / name;
    if (backend == Backend::kSmoother) {
      const SmoothingRun smoothed =
          RunSmoothing(pipeline, dataset, prepared, target, config.smoothing,
                       &filter_run->results.estimate, progress);
      WriteMappingResults(out, smoothed.run.results);
      WriteNetworkGraph(out / "graph.g2o", smoothed.run.results.estimate, dataset,
                        smoothed.measurements);
      PrintSmootherSummary(smoothed);
      std::cout << "  results in " << out.string() << "\n";
      if (!smoothed.summary.usable) exit_code = 2;
      continue;
    }
    std::unique_ptr<Estimator> estimator = MakeEstimator(backend, dataset, backend_options);
    const MappingRun run = pipeline.Filter(dataset, prepared, *estimator, name, progress);
    WriteMappingResults(out, run.results);
    WriteNetworkGraph(out / "graph.g2o", run.results.estimate, dataset, prepared.measurements);
    PrintSummary(prepared, name, run);
    std::cout << "  results in " << out.string() << "\n";
  }
  return exit_code;
}

}  // namespace

void AddMapCommand(CLI::App& app) {
  auto args = std::make_shared<MapArgs>();
  auto* cmd = app.add_subcommand(
      "map",
      "Map the cameras of a dataset: detect, calibrate each camera, then filter (ekf) and/or "
      "refine the whole run (smoother)");
  cmd->add_option("--dataset", args->dataset, "Dataset folder (camnet/io/dataset.h)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Results folder to write")->required();
  std::string names;
  for (const std::string& n : BackendNames()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--backend", args->backend,
                  "Back-end(s), comma separated, of: " + names +
                      "; `both` = ekf,smoother (each then in its own subfolder of --out)")
      ->capture_default_str();
  cmd->add_option("--config", args->config,
                  "YAML with pipeline/detector/calibration/pose_estimate/ekf/smoother sections")
      ->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", args->quiet, "No progress output");
  cmd->callback([args] { SetExitCode(RunMap(*args)); });
}

}  // namespace camnet::cli
