#pragma once
// The exploration study (`camnet experiment explore`, docs/exploration.md): the paper's Table 2
// and Fig. 9 / 10 over many worlds. Every (size, seed, strategy) is one closed-loop exploration
// of a world drawn for that size and seed; each is scored for every back-end asked for (for a
// strategy that does not read covariances the run is the same for both, so it is run once and
// both maps are scored). Jobs can be split into shards (`--shard i/n`) and the shards' JSON
// merged, so a cluster scheduler can spread a large sweep.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "camnet/eval/mean_interval.h"
#include "camnet/experiment/exploration_run.h"
#include "camnet/pipeline/pipeline_config.h"

namespace camnet {

// The worlds: "delaunay" and "complete" (random camera graphs of `size` nodes, about 50 m^2
// per node), "hospital" (the Stage hospital floor plan, `size` cameras at random free points of
// the building with clearance, its Delaunay graph routed by A*; needs the external data),
// "hospital_corridor" (the same building, `size` cameras evenly spaced along its main corridor:
// a chain),
// "small_office" (the project's own floor plan in datasets/, its 6 cameras; size ignored) and
// "office" (config/office.yaml's cycle of cameras; size ignored).
const std::vector<std::string>& ExploreWorldClasses();

struct ExploreStudyOptions {
  std::string world_class = "delaunay";
  std::vector<int> sizes = {30};
  int seeds = 20;  // the world (graph, camera placement) and the noise both follow the seed
  int first_seed = 1;
  std::vector<std::string> strategies = {"depth", "nearest", "origin"};
  std::vector<Backend> backends = {Backend::kEkf};
  MappingConfig config;
  std::string config_file;    // where `config` was read from, for the record ("" = defaults)
  bool building_map = true;   // ExploreOptions::building_map ("knowledge": "map" or "edges")
  double navigation_m = 0.0;  // the navigation test after each mapping (0: none)
  Sightings sightings = Sightings::kAll;  // ExplorationOptions::sightings
  AdaptiveOptions adaptive;               // for the adaptive / bound strategies
  int threads = 2;
  int shard_index = 0;  // this process runs the jobs with index % shard_count == shard_index
  int shard_count = 1;
  std::filesystem::path source_dir;   // the checkout (config/, datasets/)
  std::filesystem::path shared_data;  // ../shared/data, for the hospital (may be empty)
  void Validate() const;              // std::invalid_argument naming the field
};

// The scenario YAML of a world of the class (std::invalid_argument for an unknown class, and
// ConfigError-free paths: the hospital's needs shared_data).
std::string ExploreWorldYaml(const ExploreStudyOptions& options, int size, int seed);

struct ExploreStudyCamera {
  int cam = 0;
  double x = 0.0, y = 0.0;              // estimated position
  double truth_x = 0.0, truth_y = 0.0;  // true position
  double cov_xx = 0.0, cov_xy = 0.0, cov_yy = 0.0;
  double error_m = 0.0;  // position error, world frame
};

// One back-end's map of one run.
struct ExploreStudyScore {
  int cameras_mapped = 0;
  double sigma3_area_m2_mean = 0.0;
  double camera_error_mean_m = 0.0;  // mean over cameras of the position error, world frame
  double camera_error_max_m = 0.0;
  double camera_rmse_m = 0.0;
  double camera_rmse_aligned_m = 0.0;
  // In the frame of the first mapped camera (camnet/eval/origin_frame.h): the mean 3-sigma
  // area and the mean position error over the other cameras.
  double sigma3_area_origin_m2_mean = 0.0;
  double camera_error_origin_mean_m = 0.0;
  double navigation_error_m = 0.0;  // NaN without the navigation test (EKF only)
  double navigation_sigma3_area_m2 = 0.0;
  std::vector<ExploreStudyCamera> cameras;
};

struct ExploreStudyRun {
  std::string world_class;
  int size = 0;
  int seed = 0;
  std::string strategy;
  int cameras_total = 0;
  int decisions = 0;
  double distance_m = 0.0;
  double planner_seconds_mean = 0.0;
  double planner_seconds_max = 0.0;
  double run_seconds = 0.0;
  // For a strategy that reads the belief: the back-end it decided on (its only score), the
  // medians of its forecasts' realized / predicted traces, and its verdict. Empty otherwise.
  std::string driven_by;
  ForecastSummary forecast;  // its medians (the counts are not recorded in the study)
  std::string verdict;
  std::map<std::string, ExploreStudyScore> scores;  // by back-end name
  // The world's graph (for drawing Fig. 9): node positions and edges (node pairs).
  std::vector<std::array<double, 2>> nodes;
  std::vector<std::array<int, 2>> edges;
};

// A run that threw: which one, and what it threw. The study records it and goes on with the
// others, so one failing run loses no other's work.
struct ExploreStudyFailure {
  std::string world_class;
  int size = 0;
  int seed = 0;
  std::string strategy;
  std::string driven_by;  // as ExploreStudyRun::driven_by ("" for the paper's strategies)
  std::string error;
};

struct ExploreStudyResult {
  std::vector<ExploreStudyRun> runs;
  std::vector<ExploreStudyFailure> failures;  // in job order, like the runs
};

// The runs a strategy makes of each world: one per back-end that drives it for a strategy that
// reads the belief ("ekf", "smoother", as ExploreStudyRun::driven_by), else one ("").
std::vector<std::string> ExploreStudyDrivers(const ExploreStudyOptions& options,
                                             const std::string& strategy);

// One closed-loop exploration (empty: RunExploration; a test may pass another to inject a
// failure).
using ExploreFunction = std::function<ExploreOutcome(const ExplorationWorld&, const ExploreOptions&,
                                                     std::uint64_t seed)>;

// Runs this shard's jobs on options.threads workers, in job order. `progress(done, total)` after
// each job (a size and seed: all its strategies). A run that throws is recorded in `failures`
// (a world that cannot be built fails all the runs of its job); nothing else is lost.
ExploreStudyResult RunExploreStudy(const ExploreStudyOptions& options,
                                   const std::function<void(int, int)>& progress = {},
                                   const ExploreFunction& explore = {});

// The summary of runs of one (world class, size, strategy, back-end).
struct ExploreCell {
  std::string world_class;
  int size = 0;
  std::string strategy;
  std::string backend;
  int runs = 0;
  MeanInterval area;         // of the runs' mean camera 3-sigma area (m^2)
  MeanInterval distance;     // m
  MeanInterval error;        // of the runs' mean camera position error (m, world frame)
  double error_min_m = 0.0;  // over runs of the mean error
  double error_max_m = 0.0;
  MeanInterval rmse_aligned;
  MeanInterval area_origin;   // of the runs' mean 3-sigma area in the first camera's frame
  MeanInterval error_origin;  // of the runs' mean position error in that frame (m)
  double error_origin_min_m = 0.0;
  double error_origin_max_m = 0.0;
  MeanInterval navigation_error;  // when the runs have the navigation test
  MeanInterval navigation_area;
};

// Least squares of the runs' mean camera error in the first camera's frame against the world
// size, per strategy and back-end (Fig. 10d): the slope with its 95 % interval (Student t,
// n - 2 dof).
struct ErrorGrowth {
  std::string world_class;
  std::string strategy;
  std::string backend;
  int runs = 0;
  double slope_m_per_node = 0.0;
  double slope_lower = 0.0;
  double slope_upper = 0.0;
  double intercept_m = 0.0;
};

struct ExploreStudySummary {
  std::vector<ExploreCell> cells;
  std::vector<ErrorGrowth> growth;  // with two sizes or more
};

ExploreStudySummary SummarizeExploreStudy(const std::vector<ExploreStudyRun>& runs);

// The study's JSON: the options, the summary, every run and every failed run
// ("failed_runs"). Without timing (with_timing false) the same options give the same bytes,
// and so do the merged shards of that study.
std::string ExploreStudyJson(const ExploreStudyOptions& options, const ExploreStudyResult& result,
                             bool with_timing = true);

// A study JSON read back: its options (all but `config`, of which only config_file is
// recorded), its runs and its failed runs (none in studies written before 2026-12-25).
struct ExploreStudyFile {
  std::filesystem::path file;
  ExploreStudyOptions options;
  ExploreStudyResult result;
};
// ConfigError "file: ..." for a file that is not a study.
ExploreStudyFile ReadExploreStudy(const std::filesystem::path& file);

// The shards of one study (`--shard i/n`, i = 0..n-1) as the study one process would have
// written: its options with the shard 0/1 and its runs in the order one process runs them.
// std::invalid_argument naming the file for shards of different studies (any option but the
// shard differs), a shard given twice or missing, or a run (or failed run) that is not its
// shard's. Every run of the study must be there, as a run or as a failed run.
ExploreStudyFile MergeExploreStudyShards(const std::vector<ExploreStudyFile>& shards);

}  // namespace camnet
