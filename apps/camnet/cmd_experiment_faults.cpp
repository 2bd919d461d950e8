// `camnet experiment faults --scenario config/office.yaml --faults F.yaml --seeds 20`: the
// faults study of docs/reliability.md (camnet/experiment/fault_study.h). Each seed is mapped
// clean and with the faults; prints per seed the camera position RMSE of both back-ends in both
// runs and what the moved-camera test reported, then the means and the detection counts, and
// writes them as JSON with --out.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/core/limits.h"
#include "camnet/eval/chi2.h"
#include "camnet/experiment/fault_study.h"
#include "camnet/experiment/seed_runner.h"
#include "camnet/io/atomic_file.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/sim/scenario.h"

namespace camnet::cli {
namespace {

struct FaultStudyArgs {
  std::string scenario = "config/office.yaml";
  std::string faults;
  std::string config;
  int seeds = 20;
  int first_seed = 1;
  int threads = 2;
  bool no_smoother = false;
  double odometry_noise_scale = 1.0;
  std::string out;
};

int RunStudy(const FaultStudyArgs& args) {
  FaultStudyOptions options;
  options.scenario = LoadScenario(args.scenario);
  if (!args.faults.empty()) LoadFaults(args.faults, &options.scenario);
  options.scenario.options.odometry_noise =
      options.scenario.options.odometry_noise.Scaled(args.odometry_noise_scale);
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  options.smoother = !args.no_smoother;
  std::vector<InputPath> inputs = {{args.config, "--config"}};
  for (const auto& file : options.scenario.inputs) inputs.push_back({file, "--scenario"});
  CheckOutputPath(args.out, "--out", inputs);
  CheckOutputFolderExists(args.out, "--out");

  const std::vector<FaultSeedResult> results = RunSeeds<FaultSeedResult>(
      args.seeds, args.first_seed, args.threads,
      [&](int seed) { return RunFaultSeed(options, seed); },
      [](int done, int total) {
        std::fprintf(stderr, "\rseeds %d/%d%s", done, total, done == total ? "\n" : "");
      });
  const FaultStudySummary s = SummarizeFaultStudy(results);
  std::printf("%d seeds of %s with the faults of %s\n", args.seeds, args.scenario.c_str(),
              args.faults.empty() ? "the scenario" : args.faults.c_str());
  std::printf("%5s | %9s %9s | %9s %9s | %8s %8s | %5s %5s %8s %5s %5s\n", "seed", "ekf clean",
              "faulty", "smo clean", "faulty", "outliers", "gated", "moves", "found", "delay s",
              "FA cl", "FA fa");
  for (const FaultSeedResult& r : results) {
    std::printf("%5d | %9.4f %9.4f | %9.4f %9.4f | %8d %8d | %5d %5d %8.1f %5d %5d\n", r.seed,
                r.clean.ekf_camera_rmse_m, r.faulty.ekf_camera_rmse_m,
                r.clean.smoother_camera_rmse_m, r.faulty.smoother_camera_rmse_m,
                r.faulty.outlier_tags, r.faulty.ekf_rejected, r.moves_applied, r.moves_detected,
                r.max_delay_s, r.false_alarms_clean, r.false_alarms_faulty);
  }
  const bool pass_test = !results.empty() && results.front().faulty.smoother_move_test;
  if (pass_test) {
    double expected_found = 0.0;
    int with_split = 0;
    std::printf(
        "\nsmoother per-pass test, the split after each applied move: statistic, its likelihood "
        "ratio (nan: not solved), threshold, sigma of the before-after difference along world x "
        "y z, non-centrality of the move, the probability the bound gives of reporting it; the "
        "clean run's largest statistic and likelihood ratio\n");
    std::printf("%5s | %9s %9s %9s | %7s %7s %7s | %9s %8s %8s | %9s %9s\n", "seed", "statistic",
                "LR", "thresh", "sx m", "sy m", "sz m", "noncentr", "P(found)", "reported",
                "clean max", "max LR");
    for (const FaultSeedResult& r : results) {
      double clean_max = 0.0;
      double clean_max_ratio = std::numeric_limits<double>::quiet_NaN();
      for (double t : r.clean.split_statistics) clean_max = std::max(clean_max, t);
      for (double t : r.clean.split_likelihood_ratios) {
        if (!std::isnan(t))
          clean_max_ratio = std::isnan(clean_max_ratio) ? t : std::max(clean_max_ratio, t);
      }
      std::printf("%5d | %9.2f %9.2f %9.2f | %7.4f %7.4f %7.4f | %9.1f %8.4f %8s | %9.2f %9.2f\n",
                  r.seed, r.faulty.move_statistic, r.faulty.move_likelihood_ratio,
                  r.faulty.move_threshold, r.faulty.move_sigma_x_m, r.faulty.move_sigma_y_m,
                  r.faulty.move_sigma_z_m, r.faulty.move_noncentrality,
                  r.faulty.move_detection_probability, r.faulty.move_split_reported ? "yes" : "no",
                  clean_max, clean_max_ratio);
      if (std::isfinite(r.faulty.move_detection_probability)) {
        expected_found += r.faulty.move_detection_probability;
        ++with_split;
      }
    }
    if (with_split > 0) {
      std::printf("the bound expects %.2f of these %d splits reported (mean P(found) %.4f)\n",
                  expected_found, with_split, expected_found / with_split);
    }
    // The clean runs' law: chi-square(6) has mean 6, 5 % above its 95 % quantile and 0.1 %
    // above its 99.9 % one.
    std::size_t splits = 0;
    for (const FaultSeedResult& r : results) splits += r.clean.split_statistics.size();
    const auto law = [&](const char* name, std::vector<double> FaultRunResult::*values) {
      std::vector<double> all;
      for (const FaultSeedResult& r : results) {
        for (double t : r.clean.*values) {
          if (!std::isnan(t)) all.push_back(t);
        }
      }
      if (all.empty()) return;
      const double q95 = Chi2Quantile(0.95, 6.0), q999 = Chi2Quantile(0.999, 6.0);
      double sum = 0.0;
      int above95 = 0, above999 = 0;
      for (double t : all) {
        sum += t;
        above95 += t > q95 ? 1 : 0;
        above999 += t > q999 ? 1 : 0;
      }
      const double n = static_cast<double>(all.size());
      std::printf(
          "clean runs, the %s of %zu of their %zu splits: mean %.2f (chi-square(6): 6), %.1f %% "
          "above its 95 %% quantile (5 %%), %.1f %% above its 99.9 %% quantile (0.1 %%)\n",
          name, all.size(), splits, sum / n, 100.0 * above95 / n, 100.0 * above999 / n);
    };
    law("statistics", &FaultRunResult::split_statistics);
    // Only the candidates' are solved, unless move_all_likelihood_ratios.
    law("likelihood ratios", &FaultRunResult::split_likelihood_ratios);
  }
  std::printf(
      "\ncamera position RMSE, mean over seeds: ekf %.4f m clean, %.4f m faulty (x%.3f); "
      "smoother %.4f m clean, %.4f m faulty (x%.3f)\n",
      s.ekf_clean_m, s.ekf_faulty_m, s.ekf_faulty_m / s.ekf_clean_m, s.smoother_clean_m,
      s.smoother_faulty_m, s.smoother_faulty_m / s.smoother_clean_m);
  std::printf(
      "  after the SE(2) alignment: ekf %.4f m clean, %.4f m faulty (x%.3f); smoother %.4f m "
      "clean, %.4f m faulty (x%.3f)\n",
      s.ekf_clean_aligned_m, s.ekf_faulty_aligned_m, s.ekf_faulty_aligned_m / s.ekf_clean_aligned_m,
      s.smoother_clean_aligned_m, s.smoother_faulty_aligned_m,
      s.smoother_faulty_aligned_m / s.smoother_clean_aligned_m);
  std::printf(
      "moved cameras: every move found on %d of %d seeds with a move; false alarms on %d "
      "clean seeds and on %d faulty seeds (of %d)\n",
      s.seeds_all_moves_detected, s.seeds_with_moves, s.seeds_false_alarm_clean,
      s.seeds_false_alarm_faulty, s.seeds);
  if (!args.out.empty()) {
    WriteFileAtomically(
        args.out, FaultStudyJson(args.scenario, args.faults, args.first_seed, options, results, s));
  }
  return 0;
}

}  // namespace

void AddExperimentFaultsCommand(CLI::App& experiment) {
  auto args = std::make_shared<FaultStudyArgs>();
  auto* cmd = experiment.add_subcommand(
      "faults", "Clean vs faulty runs over seeds: camera RMSE with outliers, moved-camera test");
  cmd->add_option("--scenario", args->scenario, "Scenario YAML")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  cmd->add_option("--faults", args->faults,
                  "YAML with the keys of a scenario's faults: section (replaces the scenario's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", args->config, "Mapping config YAML (pipeline, ekf, smoother)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->seeds, "Number of seeds")
      ->check(CLI::Range(1, limits::kMaxSeeds))
      ->capture_default_str();
  cmd->add_option("--first-seed", args->first_seed, "First seed")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Seeds run in parallel")
      ->check(CLI::Range(1, limits::kMaxThreads))
      ->capture_default_str();
  cmd->add_option("--odometry-noise-scale", args->odometry_noise_scale,
                  "Multiply k_d, k_r, k_drift of the scenario")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--no-smoother", args->no_smoother, "Map with the EKF only (faster)");
  cmd->add_option("--out", args->out, "Write the study as JSON");
  cmd->callback([args] { SetExitCode(RunStudy(*args)); });
}

}  // namespace camnet::cli
