// `camnet crlb --dataset D --out DIR`: the Cramér–Rao bound of a simulated run
// (camnet/pipeline/cramer_rao.h): the smoother's problem at the ground truth, its Fisher
// information inverted block by block. The run's calibrations and measurements come from its
// replay through the mapping session (RunMapping, the EKF only), as `camnet map` makes them.
// Writes DIR/crlb.yaml and DIR/crlb.json and prints each camera's bound. docs/accuracy.md.

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "camnet/commands.h"
#include "camnet/io/cramer_rao_bound.h"
#include "camnet/io/dataset.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/cramer_rao.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

struct CrlbArgs {
  std::string dataset;
  std::string out;
  std::string config;
  double pixel_sigma = 0.0;
  bool no_calibration_images = false;
};

double RootTrace(const Eigen::MatrixXd& m) { return std::sqrt(m.trace()); }

int RunCrlb(const CrlbArgs& args) {
  CheckOutputPath(args.out, "--out", {{args.dataset, "--dataset"}, {args.config, "--config"}});
  Dataset dataset = ReadDataset(args.dataset);
  if (!dataset.groundtruth) {
    spdlog::error("{} has no ground truth: the bound is taken at the truth", args.dataset);
    return 1;
  }
  if (args.pixel_sigma > 0.0) dataset.pixel_sigma = args.pixel_sigma;
  SessionOptions options;
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  SmoothingOptions smoothing = options.config.smoothing;
  if (args.no_calibration_images) smoothing.use_calibration_images = false;
  const MappingOutcome outcome = RunMapping(dataset, args.dataset, options, false);
  const MappingPipeline pipeline(options.config.pipeline);
  const TargetModel target = LoadTarget(dataset.target_config);
  const CramerRaoBound bound =
      ComputeCramerRaoBound(pipeline, dataset, outcome.session.prepared, target, smoothing);
  WriteCramerRaoBound(args.out, bound);

  std::printf(
      "crlb: %s, %d variables, %d corner + %d odometry residuals, corner noise %.3f px assumed "
      "(%.3f px RMS at the truth), %.2f s\n",
      bound.dataset_name.c_str(), bound.num_variables, bound.num_corner_residuals,
      bound.num_odometry_residuals, bound.pixel_sigma_px, bound.corner_residual_rms_px,
      bound.seconds);
  std::printf("%4s | %9s %9s %9s | %9s %9s | %8s %8s %8s %8s\n", "cam", "pos (m)", "aligned",
              "z (m)", "orient.", "yaw (deg)", "fx (px)", "fy", "cx", "cy");
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (const CameraBound& c : bound.cameras) {
    std::printf("%4d | %9.4f %9.4f %9.4f | %9.4f %9.4f | %8.3f %8.3f %8.3f %8.3f\n", c.cam,
                RootTrace(c.pose.topLeftCorner<3, 3>()),
                c.has_position_aligned ? RootTrace(c.position_aligned) : NAN,
                std::sqrt(c.pose(2, 2)), kDeg * RootTrace(c.pose.bottomRightCorner<3, 3>()),
                kDeg * std::sqrt(c.pose(5, 5)), std::sqrt(c.intrinsics(0, 0)),
                std::sqrt(c.intrinsics(1, 1)), std::sqrt(c.intrinsics(2, 2)),
                std::sqrt(c.intrinsics(3, 3)));
  }
  std::printf("(square roots of traces: the RMS error no unbiased estimator can beat)\n");
  std::printf("wrote %s/crlb.yaml and crlb.json\n", args.out.c_str());
  return 0;
}

}  // namespace

void AddCrlbCommand(CLI::App& app) {
  auto args = std::make_shared<CrlbArgs>();
  auto* cmd = app.add_subcommand(
      "crlb",
      "Cramér–Rao bound of a simulated run: the smoother's Fisher information at the ground "
      "truth, inverted block by block (cameras' poses and intrinsics, the trajectory)");
  cmd->add_option("--dataset", args->dataset, "Dataset folder (with ground truth)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Output folder: crlb.yaml, crlb.json")->required();
  cmd->add_option("--config", args->config,
                  "Mapping config YAML (its pipeline and smoother sections pose the problem)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--pixel-sigma", args->pixel_sigma,
                  "Corner noise the bound assumes, px (default: the dataset's pixel_sigma)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-calibration-images", args->no_calibration_images,
                "Leave each camera's calibration images out, as the smoother's "
                "--no-calibration-images does");
  cmd->callback([args] { SetExitCode(RunCrlb(*args)); });
}

}  // namespace camnet::cli
