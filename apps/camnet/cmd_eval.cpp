// `camnet eval --dataset DIR --results DIR [--out FILE]`: compares a results folder with the
// dataset's ground truth and writes metrics.json (camnet/eval/metrics_json.h; default
// RESULTS/metrics.json), printing the headline numbers.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/eval/metrics.h"
#include "camnet/eval/metrics_json.h"
#include "camnet/eval/results_match.h"
#include "camnet/io/dataset.h"
#include "camnet/io/output_guard.h"
#include "camnet/io/results.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string dataset;
  std::string results;
  std::string out;
};

void PrintMap(const MapMetrics& m) {
  std::cout << m.source << ": robot ATE " << m.robot.ate_rmse_m << " m (max " << m.robot.ate_max_m
            << "; " << m.robot.ate_aligned_rmse_m << " m after the SE(2) alignment), final NEES "
            << m.robot.final_nees << " (3 dof); cameras " << m.cameras.size()
            << " mapped, position RMSE " << m.camera_position_rmse_m << " m (max "
            << m.camera_position_max_m << "), orientation RMSE " << m.camera_orientation_rmse_deg
            << " deg, mean NEES " << m.camera_nees_mean << " (6 dof; floor chart "
            << m.camera_nees_floor_mean << "), 3-sigma area sum " << m.ellipse_area_3sigma_sum_m2
            << " m^2\n";
}

int RunEval(const EvalArgs& args) {
  const fs::path out =
      args.out.empty() ? fs::path(args.results) / "metrics.json" : fs::path(args.out);
  // The results folder itself holds the default metrics.json: its files are the inputs.
  std::vector<InputPath> inputs = {{args.dataset, "--dataset"}};
  for (const fs::path& file : MappingResultsInputs(args.results))
    inputs.push_back({file, "--results"});
  CheckOutputPath(out, "--out", inputs);
  CheckOutputFolderExists(out, "--out");
  const Dataset dataset = ReadDataset(args.dataset);
  if (!dataset.groundtruth) {
    std::cerr << "error: dataset '" << args.dataset << "' has no ground truth\n";
    return 1;
  }
  const MappingResults results = ReadMappingResults(args.results);
  if (const std::string warning =
          CheckResultsMatchDataset(dataset, args.dataset, results, args.results);
      !warning.empty()) {
    std::cerr << "warning: " << warning << "\n";
  }
  const Evaluation evaluation = Evaluate(dataset, results);
  WriteMetricsJson(out, evaluation);
  PrintMap(evaluation.estimate);
  if (evaluation.dead_reckoning) PrintMap(*evaluation.dead_reckoning);
  const InnovationStatistics& s = evaluation.innovations;
  std::cout << "innovations: " << s.num_observations << " (" << s.num_rejected
            << " gated out), mean chi2 of accepted " << s.mean_chi2_accepted << " (6 expected)\n"
            << "metrics in " << out.string() << "\n";
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval", "Compare mapping results with ground truth");
  cmd->add_option("--dataset", args->dataset, "Dataset folder with groundtruth/")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--results", args->results, "Results folder written by camnet map")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "metrics.json to write (default RESULTS/metrics.json)");
  cmd->callback([args] { SetExitCode(RunEval(*args)); });
}

}  // namespace camnet::cli
