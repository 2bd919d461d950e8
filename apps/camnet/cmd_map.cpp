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
#include <sstream>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/io/dataset.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/results_folder.h"
#include "camnet/pipeline/run_mapping.h"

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

void PrintSummary(const std::string& backend, const MappingRun& run) {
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
  for (const CameraMoveReport& m : run.results.camera_moves) {
    std::cout << "  camera " << m.cam << " moved: " << m.gated << " of its last " << m.window
              << " detections gated out (median chi2 " << m.median_chi2 << "), first at t_ns "
              << m.t_onset_ns << "; mapped from t_ns " << m.t_detected_ns << " on as camera "
              << m.new_cam << "\n";
  }
  const Pose2& p = run.results.estimate.final_robot.pose;
  std::cout << "  final robot pose (" << p.x << ", " << p.y << ", " << p.theta << ")\n";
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
  if (!s.initialization_warning.empty()) std::cout << "  " << s.initialization_warning << "\n";
  spdlog::debug("smoother, Ceres' report of the main solve:\n{}", s.ceres_report);
  if (smoothed.move_test) {
    const PassMoveTest& test = *smoothed.move_test;
    std::cout << "  moved-camera test: " << test.num_tests << " candidate split(s), threshold "
              << test.threshold << ", " << test.moves.size() << " move(s) found, "
              << smoothed.move_test_seconds << " s\n";
    for (const CameraMoveReport& m : test.moves) {
      std::cout << "  camera " << m.cam << " moved before its pass " << m.gated << " of "
                << m.window << " (statistic " << m.median_chi2 << "): mapped from t_ns "
                << m.t_onset_ns << " on as camera " << m.new_cam << "\n";
    }
  }
  const Pose2& p = smoothed.run.results.estimate.final_robot.pose;
  std::cout << "  final robot pose (" << p.x << ", " << p.y << ", " << p.theta << ")\n";
}

int RunMap(const MapArgs& args) {
  const std::vector<Backend> backends = ParseBackendList(args.backend);
  CheckResultsFolderPath(args.out, {{args.dataset, "--dataset"}, {args.config, "--config"}});
  const fs::path dataset_dir(args.dataset);
  const Dataset dataset = ReadDataset(dataset_dir);
  SessionOptions options;
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  const PipelineProgress progress = [&](std::string_view stage, std::size_t done,
                                        std::size_t total) {
    if (args.quiet || total == 0) return;
    if (done == total || done % std::max<std::size_t>(1, total / 50) == 0) {
      std::fprintf(stderr, "\r%-10s %5.1f%% (%zu/%zu)", std::string(stage).c_str(),
                   100.0 * done / total, done, total);
      if (done == total) std::fprintf(stderr, "\n");
    }
  };
  // The smoother also starts from the filter's map (SmoothingOptions::alternative_starts), so
  // the EKF always runs; it takes milliseconds.
  const bool smooth =
      std::find(backends.begin(), backends.end(), Backend::kSmoother) != backends.end();
  const MappingOutcome outcome = RunMapping(dataset, dataset_dir, options, smooth, progress);
  const PreparedRun& prepared = outcome.session.prepared;
  std::cout << "dataset '" << dataset.name << "': " << prepared.detections.size()
            << " image(s) with detections";
  if (outcome.num_images_detected > 0) {
    std::cout << " from " << outcome.num_images_detected << " detected image(s)";
  }
  std::cout << "\n";
  for (const auto& [cam, c] : prepared.calibrations) {
    std::cout << "  camera " << cam << ": " << (c.calibrated ? "" : "NOT calibrated: ") << c.message
              << "\n";
  }
  std::cout << "  " << prepared.measurements.size() << " relative-pose measurement(s), "
            << prepared.num_pose_failures << " detection(s) without a pose, "
            << prepared.num_before_calibration << " before their camera's calibration ("
            << outcome.detect_seconds + outcome.replay_seconds << " s)\n";

  WriteResultsFolder(args.out, backends, outcome.session);
  int exit_code = 0;
  for (Backend backend : backends) {
    if (backend == Backend::kSmoother) {
      PrintSmootherSummary(*outcome.session.smoother);
      if (!outcome.session.smoother->summary.usable) exit_code = 2;
    } else {
      PrintSummary(BackendName(backend), outcome.session.ekf);
    }
  }
  std::cout << "results in " << args.out << "\n";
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
