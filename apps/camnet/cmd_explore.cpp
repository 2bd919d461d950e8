// `camnet explore --world FILE.yaml --strategy depth|nearest|origin|adaptive|bound --backend
// ekf|smoother
// --seed N --out DIR`: one closed-loop exploration in simulation (docs/exploration.md). Writes
// DIR/ the results folder `camnet map` writes (the back-end's trajectory and camera map with
// covariances), DIR/explore.json (distance, uncertainty, errors against the truth, every
// decision) and DIR/dataset/ (the run with its ground truth, for `camnet eval`). Progress on
// stderr.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "camnet/commands.h"
#include "camnet/experiment/exploration_run.h"
#include "camnet/io/atomic_file.h"
#include "camnet/io/dataset.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/results_folder.h"
#include "camnet/sim/scenario.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;

struct ExploreArgs {
  std::string world;
  std::string strategy = "depth";
  std::string backend = "ekf";
  std::string config;
  std::uint64_t seed = 1;
  std::string out;
  std::string knowledge = "map";
  std::string sightings = "all";
  double max_distance_m = 1.0e7;
  bool quiet = false;
  AdaptiveArgs adaptive;
};

int RunExplore(const ExploreArgs& args) {
  CheckResultsFolderPath(args.out, {{args.world, "--world"}, {args.config, "--config"}});
  const ExplorationWorld world = MakeExplorationWorld(LoadScenario(args.world));
  ExploreOptions options;
  options.strategy = args.strategy;
  options.adaptive = ToAdaptiveOptions(args.adaptive);
  options.building_map = args.knowledge == "map";
  options.backend = ParseBackend(args.backend);
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  options.loop.max_distance_m = args.max_distance_m;
  options.loop.sightings = ParseSightings(args.sightings);
  const ExploreOutcome o = RunExploration(world, options, args.seed, [&](const DecisionRecord& d) {
    if (args.quiet) return;
    std::fprintf(stderr, "decision %3d at node %3d: %-40s %6.1f m, %d camera(s), %.1f m driven\n",
                 d.index, d.node, d.reason.c_str(), d.route_m, d.cameras_mapped, d.distance_m);
  });
  ReplaceFolder(args.out, [&](const fs::path& dir) {
    WriteResults(dir, {options.backend}, o.results);
    WriteFileAtomically(dir / "explore.json", ExploreJson(o));
    Dataset truth = o.truth;
    WriteDataset(dir / "dataset", truth);
  });
  for (const std::string& w : o.run.warnings) std::cout << "warning: " << w << "\n";
  std::printf(
      "explore %s, %s, %s back-end, seed %llu: %d of %d cameras mapped in %zu decisions, %.1f m "
      "driven\n  mean camera 3-sigma area %.4f m^2, camera position RMSE %.3f m (aligned %.3f m), "
      "planner %.3g s per decision\n%s  results in %s\n",
      o.world.c_str(), o.strategy.c_str(), o.backend.c_str(),
      static_cast<unsigned long long>(o.seed), static_cast<int>(o.cameras.size()), o.cameras_total,
      o.run.decisions.size(), o.distance_m, o.camera_sigma3_area_m2_mean,
      o.metrics.camera_position_rmse_m, o.metrics.camera_position_rmse_aligned_m,
      o.planner_seconds_mean, o.run.verdict.empty() ? "" : ("  " + o.run.verdict + "\n").c_str(),
      args.out.c_str());
  return 0;
}

}  // namespace

void AddKnowledgeOption(CLI::App& cmd, std::string* knowledge) {
  cmd.add_option("--knowledge", *knowledge,
                 "What the robot knows of the structure: 'edges' (at a node, the edges leaving "
                 "it; where one leads is learned by driving it) or 'map' (a building map: every "
                 "edge's ends, not the cameras)")
      ->check(CLI::IsMember({"edges", "map"}))
      ->capture_default_str();
}

void AddSightingsOption(CLI::App& cmd, std::string* sightings) {
  cmd.add_option("--sightings", *sightings,
                 "Which cameras see the robot: 'all' (every camera it passes), 'stops' (only "
                 "at the places a plan names: the one it heads for and where it ends) or 'ends' "
                 "(only where a plan ends); stops and ends for the paper's strategies only")
      ->check(CLI::IsMember({"all", "stops", "ends"}))
      ->capture_default_str();
}

void AddAdaptiveOptions(CLI::App& cmd, AdaptiveArgs* a) {
  cmd.add_option("--criterion", a->criterion,
                 "adaptive/bound: d (log det of the cameras' joint position covariance), a (its "
                 "trace), area (the sum of their 3-sigma x-y ellipse areas) or m (the sum of "
                 "each camera's own log det)")
      ->check(CLI::IsMember({"d", "a", "area", "m"}))
      ->capture_default_str();
  cmd.add_option("--lambda-units", a->lambda_units,
                 "adaptive/bound: 'absolute' (lambda in criterion units per metre) or "
                 "'relative' (lambda times sqrt(network size) / the places' spacing)")
      ->check(CLI::IsMember({"absolute", "relative"}))
      ->capture_default_str();
  cmd.add_option("--lambda", a->lambda,
                 "adaptive/bound: weight of distance (nats/m for d, m^2/m for a; default " +
                     std::to_string(AdaptiveOptions{}.lambda_start) + ")")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--lambda-end", a->lambda_end,
                 "adaptive/bound: lambda once the whole network is known (annealed linearly "
                 "with the share of cameras found; default: --lambda)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--horizon", a->horizon,
                 "adaptive/bound: goals per plan (1: a frontier; h: up to h-1 mapped cameras on "
                 "the way)")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  cmd.add_option("--robot-sigma-cap", a->robot_sigma_cap_m,
                 "adaptive/bound: relocalize first when the robot's 1-sigma position exceeds "
                 "this (m)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--bound", a->bound_m,
                 "bound: every camera's 3-sigma x-y position in the map's own frame (m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--images-per-visit", a->images_per_visit,
                 "adaptive/bound: images a camera takes of the robot passing it, as forecast "
                 "(default " +
                     std::to_string(PredictionOptions{}.images_per_visit) + ")")
      ->check(CLI::Range(1, 100000));
  cmd.add_option("--forecast-bias", a->forecast_bias,
                 "adaptive: each camera's shared image error (its intrinsics) in the forecasts, "
                 "'reducible' (noise of each visit) or 'irreducible' (a constant error of its "
                 "frame no visit removes, as the bound mode always forecasts)")
      ->check(CLI::IsMember({"reducible", "irreducible"}))
      ->capture_default_str();
}

AdaptiveOptions ToAdaptiveOptions(const AdaptiveArgs& a) {
  AdaptiveOptions o;
  o.criterion = ParseInformationCriterion(a.criterion);
  if (a.lambda >= 0.0) o.lambda_start = o.lambda_end = a.lambda;
  if (a.lambda_end >= 0.0) o.lambda_end = a.lambda_end;
  o.lambda_relative = a.lambda_units == "relative";
  o.horizon = a.horizon;
  o.robot_sigma_cap_m = a.robot_sigma_cap_m;
  o.bound_sigma3_m = a.bound_m;
  if (a.images_per_visit > 0) o.prediction.images_per_visit = a.images_per_visit;
  o.prediction.shared_error_irreducible = a.forecast_bias == "irreducible";
  o.Validate();
  return o;
}

void AddExploreCommand(CLI::App& app) {
  auto args = std::make_shared<ExploreArgs>();
  auto* cmd = app.add_subcommand(
      "explore",
      "Explore a simulated camera network in a closed loop: the strategy decides, the robot "
      "drives and calibrates each camera it finds, the session maps it (docs/exploration.md)");
  cmd->add_option("--world", args->world,
                  "Scenario YAML of the world (random_graph, floor_plan or waypoints)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--strategy", args->strategy,
                  "depth, nearest, origin (the paper's), adaptive or bound (docs/exploration.md); "
                  "adaptive@L / bound@L set lambda to L")
      ->check([](const std::string& spec) {
        try {
          CheckStrategySpec(spec);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      })
      ->capture_default_str();
  cmd->add_option("--backend", args->backend, "ekf or smoother: whose map is scored")
      ->check(CLI::IsMember({"ekf", "smoother"}))
      ->capture_default_str();
  cmd->add_option("--config", args->config, "Mapping config YAML (as camnet map --config)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", args->seed, "Seed of the odometry and corner noise")
      ->capture_default_str();
  cmd->add_option("--max-distance", args->max_distance_m, "Stop after driving this far (m)")
      ->check(CLI::PositiveNumber);
  AddKnowledgeOption(*cmd, &args->knowledge);
  AddSightingsOption(*cmd, &args->sightings);
  AddAdaptiveOptions(*cmd, &args->adaptive);
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args] { SetExitCode(RunExplore(*args)); });
}

}  // namespace camnet::cli
