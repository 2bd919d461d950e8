// `camnet simulate`: run a scenario in the simulator and write a complete
// dataset (odometry, detections from the fast path, ground truth; with
// --render also the camera images), with a progress bar on stderr and a
// summary on stdout. The same scenario and seed give a byte-identical folder.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "camnet/commands.h"
#include "camnet/config/config_node.h"
#include "camnet/core/limits.h"
#include "camnet/io/dataset.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/results_folder.h"
#include "camnet/sim/dataset_images.h"
#include "camnet/sim/renderer.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  bool render = false;
  double odometry_noise_scale = 1.0;
  std::optional<double> pixel_sigma;
  int threads = 0;
  bool overwrite = false;
  bool quiet = false;
};

// A one-line bar redrawn in place on stderr, only when the percentage changes.
class SimulateProgress {
 public:
  SimulateProgress(std::string label, bool enabled) : label_(std::move(label)), enabled_(enabled) {}
  void operator()(double fraction) {
    if (!enabled_) return;
    const int percent = static_cast<int>(fraction * 100.0 + 1e-9);
    if (percent == last_) return;
    last_ = percent;
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::cerr << "\r" << label_ << " [" << std::string(filled, '#')
              << std::string(kWidth - filled, ' ') << "] " << std::setw(3) << percent << "%"
              << (percent >= 100 ? "\n" : "") << std::flush;
  }

 private:
  std::string label_;
  bool enabled_;
  int last_ = -1;
};

int Run(const SimulateOptions& options) {
  const fs::path out(options.out);
  // Read the scenario first: --overwrite must never remove a folder the scenario's files are in.
  Scenario scenario = LoadScenario(options.scenario);
  std::vector<InputPath> inputs;
  for (const fs::path& file : scenario.inputs) inputs.push_back({file, "--scenario"});
  CheckResultsFolderPath(out, inputs);
  if (fs::exists(out) && !fs::is_empty(out)) {
    if (!options.overwrite) {
      std::cerr << "error: --out " << out.string()
                << " exists and is not empty (pass --overwrite to replace a dataset there)\n";
      return 1;
    }
    if (!fs::exists(out / "dataset.yaml")) {
      std::cerr << "error: --overwrite refuses " << out.string()
                << ": it holds no dataset.yaml, so it is not a dataset folder\n";
      return 1;
    }
  }

  if (options.render && !scenario.options.faults.camera_moves.empty()) {
    std::cerr << "error: --render: the scenario's faults.camera_moves are not rendered (the "
                 "renderer draws every camera where it first hung); simulate without --render\n";
    return 1;
  }
  scenario.options.odometry_noise =
      scenario.options.odometry_noise.Scaled(options.odometry_noise_scale);
  if (options.pixel_sigma) scenario.options.observation.pixel_sigma = *options.pixel_sigma;
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  SimulateProgress simulate_bar("simulate", !options.quiet);
  const ScenarioRun run = RunScenario(scenario, seed, std::ref(simulate_bar));
  Dataset dataset = run.dataset;

  // The whole folder (images and files) is written into "<out>.partial" and swapped in with one
  // rename (pipeline/results_folder.h): a run killed at any moment leaves the previous dataset
  // (with --overwrite) or none, never a mix, and a failed run leaves the old one as it was.
  ReplaceFolder(out, [&](const fs::path& staging) {
    if (options.render) {
      const Renderer renderer(LoadTarget(scenario.target_config), scenario.render);
      const int threads = options.threads > 0
                              ? options.threads
                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      SimulateProgress render_bar("render  ", !options.quiet);
      dataset.images = RenderDatasetImages(staging, renderer, scenario.cameras, run.images, threads,
                                           std::ref(render_bar));
    }
    WriteDataset(staging, dataset);
  });

  const SimulationSummary& s = run.summary;
  std::size_t corners = 0;
  for (const ImageObservation& o : *dataset.detections) corners += 4 * o.tags.size();
  std::cout << std::fixed << std::setprecision(1) << "scenario    " << scenario.name << " ("
            << options.scenario << "), seed " << seed << "\n"
            << "cameras     " << s.cameras << " (" << s.calibrated_cameras << " calibrated, "
            << dataset.calibration.size() << " calibration segments)\n"
            << "images      " << s.images << (options.render ? " rendered" : " (not rendered)")
            << ", " << dataset.detections->size() << " with detections\n"
            << "detections  " << s.detections << " tags, " << corners << " corners\n"
            << "odometry    " << dataset.odometry.size() << " records\n"
            << "distance    " << s.distance_m << " m in " << s.duration_s << " s (" << scenario.laps
            << " laps)\n"
            << "written     " << out.string() << "\n";
  if (scenario.options.faults.Any()) {
    std::cout << "faults      " << run.outlier_tags << " outlier tags";
    for (const Simulator::AppliedMove& m : run.camera_moves) {
      std::cout << "; camera " << m.cam << " moved at t_ns " << m.t_ns;
    }
    std::cout << " (the ground truth keeps each camera's pose before its move)\n";
  }
  return 0;
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand(
      "simulate", "Simulate a scenario and write a dataset (odometry, detections, ground truth)");
  cmd->add_option("-s,--scenario", options->scenario, "Scenario YAML (e.g. config/office.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", options->out, "Dataset folder to create")->required();
  cmd->add_option("--seed", options->seed,
                  "Run seed: odometry and pixel noise (default: the scenario's)");
  cmd->add_option("--odometry-noise-scale", options->odometry_noise_scale,
                  "Multiply the scenario's k_d, k_r, k_drift (noise sweeps)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--pixel-sigma", options->pixel_sigma,
                  "Corner noise of the fast observation path in px (default: the scenario's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--render", options->render,
                "Also render every image (cam<i>/data/<t_ns>.png) for the real detector");
  cmd->add_option("--threads", options->threads,
                  "Render threads, at most 256 (default 0: one per hardware thread)")
      ->check(CLI::Range(0, limits::kMaxThreads));
  cmd->add_flag("--overwrite", options->overwrite, "Replace an existing dataset in --out");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress bar");
  cmd->callback([options] { SetExitCode(Run(*options)); });
}

}  // namespace camnet::cli
