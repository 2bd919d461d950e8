// `camnet experiment explore --world-class delaunay|complete|hospital|hospital_corridor|...
// --sizes 5,10,...,50 --seeds N --strategies depth,nearest,origin --backend ekf|smoother|both`:
// the exploration study of docs/exploration.md (camnet/experiment/explore_study.h), the paper's
// Table 2 and Fig. 10d, one JSON (--out). `--shard i/n` runs one slice of the jobs;
// `camnet experiment explore-merge --out ALL.json SHARD.json...` joins the slices. Figures:
// apps/scripts/explore_figures.py.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/core/limits.h"
#include "camnet/experiment/explore_study.h"
#include "camnet/io/atomic_file.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/pipeline_config.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;

struct ExploreStudyArgs {
  std::string world_class = "delaunay";
  std::string sizes = "30";
  int seeds = 20;
  int first_seed = 1;
  std::string strategies = "depth,nearest,origin";
  std::string backend = "ekf";
  std::string config;
  double navigation_m = 0.0;
  int threads = 2;
  std::string shard = "0/1";
  std::string out;
  std::string knowledge = "map";
  std::string sightings = "all";
  AdaptiveArgs adaptive;
};

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// The external data folder: $CAMNET_SHARED_DATA, else ../shared/data beside the working folder.
fs::path SharedData() {
  if (const char* env = std::getenv("CAMNET_SHARED_DATA"); env != nullptr && *env != '\0') {
    return env;
  }
  return fs::path("..") / "shared" / "data";
}

void PrintSummary(const ExploreStudyResult& result) {
  const ExploreStudySummary s = SummarizeExploreStudy(result.runs);
  std::printf("%-12s %4s %-14s %-8s %4s | %22s | %20s | %18s\n", "world", "size", "strategy",
              "backend", "runs", "3-sigma area m^2 (95%)", "distance m (95%)", "camera error m");
  for (const ExploreCell& c : s.cells) {
    std::printf(
        "%-12s %4d %-14s %-8s %4d | %8.4f [%5.3f, %5.3f] | %7.1f [%5.0f, %5.0f] | %6.3f "
        "(%5.3f-%5.3f)\n",
        c.world_class.c_str(), c.size, c.strategy.c_str(), c.backend.c_str(), c.runs, c.area.mean,
        c.area.lower, c.area.upper, c.distance.mean, c.distance.lower, c.distance.upper,
        c.error.mean, c.error_min_m, c.error_max_m);
  }
  for (const ErrorGrowth& g : s.growth) {
    std::printf("error growth %s %s %s: %.4f m per node, 95%% [%.4f, %.4f] over %d runs\n",
                g.world_class.c_str(), g.strategy.c_str(), g.backend.c_str(), g.slope_m_per_node,
                g.slope_lower, g.slope_upper, g.runs);
  }
  for (const ExploreStudyFailure& f : result.failures) {
    std::fprintf(stderr, "failed run: %s %d, seed %d, %s%s: %s\n", f.world_class.c_str(), f.size,
                 f.seed, f.strategy.c_str(),
                 f.driven_by.empty() ? "" : (" (" + f.driven_by + "-driven)").c_str(),
                 f.error.c_str());
  }
}

// One line on stderr when runs failed (they are listed above it and in the JSON).
void ReportFailures(const ExploreStudyResult& result, const std::string& out) {
  if (result.failures.empty()) return;
  const std::size_t total = result.runs.size() + result.failures.size();
  std::fprintf(stderr, "error: %zu of %zu runs failed%s\n", result.failures.size(), total,
               out.empty()
                   ? ""
                   : ("; " + out + " holds the other " + std::to_string(result.runs.size()) +
                      " and lists the failed ones under 'failed_runs'")
                         .c_str());
}

int RunStudy(const ExploreStudyArgs& args) {
  ExploreStudyOptions options;
  options.world_class = args.world_class;
  options.sizes.clear();
  for (const std::string& s : SplitList(args.sizes)) options.sizes.push_back(std::stoi(s));
  options.seeds = args.seeds;
  options.first_seed = args.first_seed;
  options.strategies = SplitList(args.strategies);
  options.backends = ParseBackendList(args.backend);
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  options.config_file = args.config;
  options.navigation_m = args.navigation_m;
  options.building_map = args.knowledge == "map";
  options.sightings = ParseSightings(args.sightings);
  options.adaptive = ToAdaptiveOptions(args.adaptive);
  options.threads = args.threads;
  if (std::sscanf(args.shard.c_str(), "%d/%d", &options.shard_index, &options.shard_count) != 2) {
    throw CLI::ValidationError("--shard", "expected i/n, got '" + args.shard + "'");
  }
  if (!args.out.empty()) {
    CheckOutputPath(args.out, "--out", {{args.config, "--config"}});
    CheckOutputFolderExists(args.out, "--out");
  }
  options.source_dir = fs::current_path();
  options.shared_data = SharedData();
  options.Validate();
  const ExploreStudyResult result = RunExploreStudy(options, [](int done, int total) {
    std::fprintf(stderr, "\rjobs %d/%d%s", done, total, done == total ? "\n" : "");
  });
  PrintSummary(result);
  if (!args.out.empty()) WriteFileAtomically(args.out, ExploreStudyJson(options, result));
  ReportFailures(result, args.out);
  return result.failures.empty() ? 0 : 1;
}

}  // namespace

void AddExperimentExploreCommand(CLI::App& experiment) {
  auto args = std::make_shared<ExploreStudyArgs>();
  auto* cmd = experiment.add_subcommand(
      "explore", "Exploration strategies over many worlds: uncertainty, distance, error growth");
  cmd->add_option("--world-class", args->world_class,
                  "delaunay, complete, hospital, hospital_corridor (both need ../shared/data), "
                  "small_office or office")
      ->check(CLI::IsMember(ExploreWorldClasses()))
      ->capture_default_str();
  cmd->add_option("--sizes", args->sizes, "Comma-separated world sizes (camera nodes)")
      ->capture_default_str();
  cmd->add_option("--seeds", args->seeds, "Worlds (and noise draws) per size")
      ->check(CLI::Range(1, limits::kMaxSeeds))
      ->capture_default_str();
  cmd->add_option("--first-seed", args->first_seed, "First seed")->capture_default_str();
  cmd->add_option(
         "--strategies", args->strategies,
         "Comma-separated: depth, nearest, origin, adaptive, bound, adaptive@L (lambda L: a "
         "lambda sweep)")
      ->capture_default_str();
  cmd->add_option("--backend", args->backend, "ekf, smoother or both: whose maps are scored")
      ->capture_default_str();
  cmd->add_option("--config", args->config, "Mapping config YAML")->check(CLI::ExistingFile);
  cmd->add_option("--navigation", args->navigation_m,
                  "After each mapping, the navigation test over a fixed path of about this many "
                  "metres (EKF; 0: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", args->threads, "Jobs run in parallel")
      ->check(CLI::Range(1, limits::kMaxThreads))
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "Run slice i of n of the jobs (i/n)")
      ->capture_default_str();
  AddKnowledgeOption(*cmd, &args->knowledge);
  AddSightingsOption(*cmd, &args->sightings);
  AddAdaptiveOptions(*cmd, &args->adaptive);
  cmd->add_option("--out", args->out, "Write the study as JSON");
  cmd->callback([args] { SetExitCode(RunStudy(*args)); });

  auto files = std::make_shared<std::vector<std::string>>();
  auto merged = std::make_shared<std::string>();
  auto* merge = experiment.add_subcommand(
      "explore-merge", "Join the shards of an exploration study (--shard i/n) into one JSON");
  merge->add_option("--out", *merged, "The joined study")->required();
  merge->add_option("shards", *files, "The shards' JSON files")
      ->required()
      ->check(CLI::ExistingFile);
  merge->callback([files, merged] {
    std::vector<InputPath> inputs;
    for (const std::string& f : *files) inputs.push_back({f, "shard"});
    CheckOutputPath(*merged, "--out", inputs);
    CheckOutputFolderExists(*merged, "--out");
    std::vector<ExploreStudyFile> shards;
    for (const std::string& f : *files) shards.push_back(ReadExploreStudy(f));
    const ExploreStudyFile study = MergeExploreStudyShards(shards);
    PrintSummary(study.result);
    WriteFileAtomically(*merged, ExploreStudyJson(study.options, study.result));
    // The shards' failed runs were reported when they ran: the merge itself succeeded.
    SetExitCode(0);
  });
}

}  // namespace camnet::cli
