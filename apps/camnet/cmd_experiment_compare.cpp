// `camnet experiment compare --scenario config/office.yaml --seeds 20 [--odometry-noise-scale S]`:
// the filter-vs-smoother study of docs/filter_vs_smoother.md (camnet/experiment/compare_study.h).
// Prints the per-seed table, the means and the consistency tests (with --crlb, both back-ends'
// efficiency against the Cramér–Rao bound: docs/accuracy.md), and writes them as JSON with
// --out.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/core/limits.h"
#include "camnet/eval/efficiency.h"
#include "camnet/experiment/compare_study.h"
#include "camnet/io/atomic_file.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/sim/scenario.h"

namespace camnet::cli {
namespace {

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
  bool crlb = false;
  std::string ekf_jacobians;  // empty: the config's ekf section decides
  std::string out;
};

void PrintCameraNees(const char* name, int chart, const CameraNeesTests& t) {
  std::printf("camera NEES %-8s (%s) %8.3f over %d camera poses, 95%% band [%.3f, %.3f]: %s\n",
              name, chart == 0 ? "box-plus" : "floor chart", t.pooled.average, t.pooled.samples,
              t.pooled.band.lower, t.pooled.band.upper, t.pooled.inside ? "inside" : "OUT");
  if (t.joint.dof > 0) {
    std::printf(
        "  joint (each seed's cameras at once): %.3f per dof over %d seeds (%d dof), 95%% band "
        "[%.3f, %.3f]: %s\n",
        t.joint.per_dof, t.joint.seeds, t.joint.dof, t.joint.lower, t.joint.upper,
        t.joint.inside ? "inside" : "OUT");
  }
  if (t.per_seed.interval.count >= 2) {
    std::printf(
        "  per seed: mean of %d seeds' averages %.3f, 95%% interval [%.3f, %.3f] (Student t): "
        "6 %s; median %.3f\n",
        t.per_seed.interval.count, t.per_seed.interval.mean, t.per_seed.interval.lower,
        t.per_seed.interval.upper, t.per_seed.contains_dof ? "inside" : "OUT", t.per_seed.median);
  }
}

int RunStudy(const CompareStudyArgs& args) {
  CompareStudyOptions options;
  options.scenario = LoadScenario(args.scenario);
  options.scenario.options.odometry_noise =
      options.scenario.options.odometry_noise.Scaled(args.odometry_noise_scale);
  if (args.pixel_sigma) options.scenario.options.observation.pixel_sigma = *args.pixel_sigma;
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  if (!args.ekf_jacobians.empty()) {
    options.config.ekf = WithEkfJacobians(options.config.ekf, args.ekf_jacobians);
  }
  std::vector<InputPath> inputs = {{args.config, "--config"}};
  for (const auto& file : options.scenario.inputs) inputs.push_back({file, "--scenario"});
  CheckOutputPath(args.out, "--out", inputs);
  CheckOutputFolderExists(args.out, "--out");
  options.check_optimum = args.check_optimum;
  options.truth_intrinsics = args.truth_intrinsics;
  options.crlb = args.crlb;

  const std::vector<CompareSeedResult> results = RunSeeds<CompareSeedResult>(
      args.seeds, args.first_seed, args.threads,
      [&](int seed) { return RunCompareSeed(options, seed); },
      [](int done, int total) {
        std::fprintf(stderr, "\rseeds %d/%d%s", done, total, done == total ? "\n" : "");
      });
  const CompareStudySummary summary = SummarizeCompareStudy(results);

  std::printf("%d seeds of %s, odometry noise x%g, corner noise %g px%s\n", args.seeds,
              args.scenario.c_str(), args.odometry_noise_scale,
              options.scenario.options.observation.pixel_sigma,
              args.truth_intrinsics ? ", intrinsics held at the truth" : "");
  std::printf("%5s | %8s %8s %8s | %8s %8s | %8s %8s | %7s %7s | %s\n", "seed", "ATE ekf", "smooth",
              "odom", "jump ekf", "smooth", "cam ekf", "smooth", "NEES e", "NEES s", "start");
  for (const CompareSeedResult& r : results) {
    std::printf("%5d | %8.3f %8.3f %8.3f | %8.3f %8.3f | %8.3f %8.3f | %7.1f %7.1f | %s%s\n",
                r.seed, r.ekf.ate_m, r.smoother.ate_m, r.odometry.ate_m, r.ekf.max_jump_m,
                r.smoother.max_jump_m, r.ekf.camera_rmse_m, r.smoother.camera_rmse_m,
                FiniteMean(r.ekf.camera_nees[0]), FiniteMean(r.smoother.camera_nees[0]),
                r.smoother_start.c_str(),
                r.smoother.ok ? "" : "  (smoother solve or covariance failed)");
  }
  std::printf("the smoother's answer came from the start:");
  for (const auto& [name, count] : summary.chosen_starts) {
    std::printf(" %s %d", name.c_str(), count);
  }
  std::printf(" (of %zu seeds)\n", results.size());
  if (args.check_optimum) {
    std::printf(
        "optimum check: the answer's cost is above the truth start's by more than %.0e on %d of "
        "%zu seeds (largest relative gap %.2e)\n",
        summary.optimum.relative_tolerance, summary.optimum.seeds_above, results.size(),
        summary.optimum.largest_gap);
  }
  std::printf("\nmeans over seeds              %10s %10s %10s %9s\n", "ekf", "smoother", "odometry",
              "s/e");
  for (const CompareStudyRow& row : summary.rows) {
    std::printf("%-28s %10.4f %10.4f %10.4f %9.3f  %s\n", row.label.c_str(), row.ekf, row.smoother,
                row.odometry, row.smoother / row.ekf, row.unit.c_str());
  }
  const char* names[] = {"ekf", "smoother"};
  for (int backend = 0; backend < 2; ++backend) {
    for (int chart = 0; chart < 2; ++chart) {
      PrintCameraNees(names[backend], chart, summary.camera_nees[backend][chart]);
    }
    std::printf("  parts (dof):");
    for (int p = 0; p < 5; ++p) {
      std::printf(" %s %.3f (%d)", CameraNeesPartNames()[p], summary.camera_nees_parts[backend][p],
                  CameraNeesPartDof()[p]);
    }
    std::printf("\n");
  }
  if (args.crlb) {
    for (int backend = 0; backend < 2; ++backend) {
      std::printf("%s", FormatEfficiencyTable(names[backend], summary.efficiency[backend]).c_str());
    }
  }
  if (!args.out.empty()) {
    WriteFileAtomically(args.out,
                        CompareStudyJson(args.scenario, args.first_seed, args.odometry_noise_scale,
                                         options, results, summary));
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
  cmd->add_option("--pixel-sigma", args->pixel_sigma,
                  "Corner noise in px (default: the scenario's observation.pixel_sigma)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--check-optimum", args->check_optimum,
                "Also solve each seed's smoother problem from the ground truth, and report how "
                "often the answer's cost is above that one (a wrong basin)");
  cmd->add_flag("--truth-intrinsics", args->truth_intrinsics,
                "Give every camera the simulator's intrinsics and hold them fixed in the smoother "
                "(isolates the poses' consistency from the calibration's)");
  cmd->add_flag("--crlb", args->crlb,
                "Also compute each seed's Cramér–Rao bound and report both back-ends' efficiency "
                "(bound / mean squared error) per camera and pooled (docs/accuracy.md)");
  cmd->add_option("--ekf-jacobians", args->ekf_jacobians,
                  "Where the EKF's Jacobians are evaluated: latest, first_estimate, or truth (the "
                  "ideal EKF, for diagnosis); default: the config's ekf section (first_estimate)")
      ->check(CLI::IsMember({"latest", "first_estimate", "truth"}));
  cmd->add_option("--out", args->out, "Write the summary as JSON");
  cmd->callback([args] { SetExitCode(RunStudy(*args)); });
}

}  // namespace camnet::cli
