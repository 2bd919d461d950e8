#include "camnet/experiment/explore_study.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "camnet/core/limits.h"
#include "camnet/eval/mean_interval.h"
#include "camnet/experiment/seed_runner.h"
#include "camnet/experiment/study_statistics.h"
#include "camnet/pipeline/backend.h"
#include "camnet/sim/scenario.h"

namespace camnet {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean and 95 % interval of the finite values (the interval collapses to the mean below two).
MeanInterval Interval(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  MeanInterval out;
  out.count = static_cast<int>(v.size());
  if (v.empty()) {
    out.mean = out.lower = out.upper = kNaN;
    return out;
  }
  if (v.size() < 2) {
    out.mean = out.lower = out.upper = v.front();
    return out;
  }
  return StudentTMeanInterval(v);
}

ExploreStudyScore Score(const ExploreOutcome& o, const MapEstimate& map,
                        const Eigen::MatrixXd& joint, const GroundTruth& truth) {
  ExploreStudyScore s;
  const MapMetrics m = ComputeMapMetrics(truth, map, &o.truth.odometry);
  s.cameras_mapped = static_cast<int>(m.cameras.size());
  std::vector<double> areas, errors;
  for (const CameraMetrics& c : m.cameras) {
    const CameraPoseEstimate* estimate = map.FindCamera(c.cam);
    const CameraTruth* t = truth.FindCamera(c.cam);
    ExploreStudyCamera cam;
    cam.cam = c.cam;
    cam.x = estimate->T_world_cam.translation().x();
    cam.y = estimate->T_world_cam.translation().y();
    cam.truth_x = t->T_world_cam.translation().x();
    cam.truth_y = t->T_world_cam.translation().y();
    cam.cov_xx = estimate->covariance(0, 0);
    cam.cov_xy = estimate->covariance(0, 1);
    cam.cov_yy = estimate->covariance(1, 1);
    cam.error_m = c.position_error_m;
    s.cameras.push_back(cam);
    areas.push_back(c.ellipse_area_3sigma_m2);
    errors.push_back(c.position_error_m);
  }
  s.sigma3_area_m2_mean = FiniteMean(areas);
  s.camera_error_mean_m = FiniteMean(errors);
  s.camera_error_max_m = errors.empty() ? kNaN : *std::max_element(errors.begin(), errors.end());
  s.camera_rmse_m = m.camera_position_rmse_m;
  s.camera_rmse_aligned_m = m.camera_position_rmse_aligned_m;
  const OriginFrameMetrics origin = OriginFrameOf(truth, map, joint);
  s.sigma3_area_origin_m2_mean = origin.sigma3_area_m2_mean;
  std::vector<double> origin_errors;
  for (const OriginFrameCamera& c : origin.cameras) origin_errors.push_back(c.position_error_m);
  s.camera_error_origin_mean_m = FiniteMean(origin_errors);
  s.navigation_error_m = kNaN;
  s.navigation_sigma3_area_m2 = kNaN;
  return s;
}

// The folder the world's relative paths resolve against (the scenario file's own, for the two
// worlds read from the checkout).
std::filesystem::path WorldBaseDir(const ExploreStudyOptions& options) {
  if (options.world_class == "office") return options.source_dir / "config";
  if (options.world_class == "small_office")
    return options.source_dir / "datasets" / "small_office";
  return options.source_dir;
}

// A strategy that decides on the belief's covariances (its path depends on the back-end).
bool ReadsBelief(const std::string& strategy) {
  return strategy.rfind("adaptive", 0) == 0 || strategy.rfind("bound", 0) == 0;
}

// The back-end that drives a run of `driver` (ExploreStudyDrivers) and the back-ends its maps
// are scored for. The paper's strategies read no covariance: one run serves both back-ends
// (its EKF map and, with the smoother, the session's final refinement of the same run). A
// strategy that reads the belief drives a run of its own on each back-end, scored on that one.
std::pair<Backend, std::vector<std::string>> Drive(const ExploreStudyOptions& options,
                                                   const std::string& driver) {
  if (!driver.empty()) return {ParseBackend(driver), {driver}};
  const auto has = [&](Backend b) {
    return std::find(options.backends.begin(), options.backends.end(), b) != options.backends.end();
  };
  std::vector<std::string> scored;
  if (has(Backend::kEkf)) scored.push_back("ekf");
  if (has(Backend::kSmoother)) scored.push_back("smoother");
  return {has(Backend::kSmoother) ? Backend::kSmoother : Backend::kEkf, scored};
}

ExploreStudyRun RunOne(const ExploreStudyOptions& options, const ExplorationWorld& world, int size,
                       int seed, const std::string& strategy, const std::string& driver,
                       const ExploreFunction& explore_fn) {
  const auto [backend, scored] = Drive(options, driver);
  ExploreOptions explore;
  explore.strategy = strategy;
  explore.adaptive = options.adaptive;
  explore.config = options.config;
  explore.navigation_m = options.navigation_m;
  explore.building_map = options.building_map;
  explore.loop.sightings = options.sightings;
  explore.backend = backend;
  const auto run_seed = static_cast<std::uint64_t>(seed);
  const ExploreOutcome o =
      explore_fn ? explore_fn(world, explore, run_seed) : RunExploration(world, explore, run_seed);
  ExploreStudyRun run;
  run.world_class = options.world_class;
  run.size = size;
  run.seed = seed;
  run.strategy = strategy;
  run.driven_by = driver;
  run.cameras_total = o.cameras_total;
  run.decisions = static_cast<int>(o.run.decisions.size());
  run.distance_m = o.distance_m;
  run.planner_seconds_mean = o.planner_seconds_mean;
  run.planner_seconds_max = o.planner_seconds_max;
  run.run_seconds = o.seconds;
  run.forecast = o.forecast;
  run.verdict = o.run.verdict;
  const GroundTruth& truth = *o.truth.groundtruth;
  for (const std::string& b : scored) {
    if (b == "ekf") {
      ExploreStudyScore s =
          Score(o, o.results.ekf.results.estimate, o.results.ekf_camera_joint_covariance, truth);
      if (o.navigation) {
        s.navigation_error_m = o.navigation->final_error_m;
        s.navigation_sigma3_area_m2 = o.navigation->final_sigma3_area_m2;
      }
      run.scores["ekf"] = s;
    } else {
      run.scores["smoother"] = Score(o, o.results.smoother->run.results.estimate,
                                     o.results.smoother->camera_joint_covariance, truth);
    }
  }
  if (seed == options.first_seed) {
    for (const Eigen::Vector2d& p : world.graph.nodes) run.nodes.push_back({p.x(), p.y()});
    for (const GraphEdge& e : world.graph.edges) run.edges.push_back({e.a, e.b});
  }
  return run;
}

// The runs of one (size, seed): every strategy on the same world. A run that throws becomes a
// failure; a world that cannot be built, a failure of every run.
ExploreStudyResult RunJob(const ExploreStudyOptions& options, int size, int seed,
                          const ExploreFunction& explore_fn) {
  ExploreStudyResult result;
  const auto fail = [&](const std::string& strategy, const std::string& driver,
                        const std::string& error) {
    result.failures.push_back({options.world_class, size, seed, strategy, driver, error});
  };
  std::optional<ExplorationWorld> world;
  try {
    const std::string name =
        options.world_class + std::to_string(size) + "_seed" + std::to_string(seed) + ".yaml";
    world = MakeExplorationWorld(
        LoadScenarioFromString(ExploreWorldYaml(options, size, seed), name, WorldBaseDir(options)));
  } catch (const std::exception& e) {
    for (const std::string& strategy : options.strategies) {
      for (const std::string& driver : ExploreStudyDrivers(options, strategy)) {
        fail(strategy, driver, std::string("the world: ") + e.what());
      }
    }
    return result;
  }
  for (const std::string& strategy : options.strategies) {
    for (const std::string& driver : ExploreStudyDrivers(options, strategy)) {
      try {
        result.runs.push_back(RunOne(options, *world, size, seed, strategy, driver, explore_fn));
      } catch (const std::exception& e) {
        fail(strategy, driver, e.what());
      }
    }
  }
  return result;
}

}  // namespace

const std::vector<std::string>& ExploreWorldClasses() {
  static const std::vector<std::string> names = {"delaunay",          "complete",     "hospital",
                                                 "hospital_corridor", "small_office", "office"};
  return names;
}

void ExploreStudyOptions::Validate() const {
  if (std::find(ExploreWorldClasses().begin(), ExploreWorldClasses().end(), world_class) ==
      ExploreWorldClasses().end()) {
    throw std::invalid_argument(
        "unknown world class '" + world_class +
        "' (known: delaunay, complete, hospital, hospital_corridor, small_office, office)");
  }
  if (sizes.empty()) throw std::invalid_argument("no sizes given");
  for (int n : sizes) {
    limits::CheckRange("size", n, 2, limits::kMaxCameras, "cameras in a world");
  }
  limits::CheckRange("seeds", seeds, 1, limits::kMaxSeeds);
  limits::CheckThreadCount("threads", threads);
  if (strategies.empty()) throw std::invalid_argument("no strategies given");
  for (const std::string& s : strategies) {
    CheckStrategySpec(s);  // throws for unknown names
    if (sightings != Sightings::kAll && ReadsBelief(s)) {
      throw std::invalid_argument(std::string("sightings '") + SightingsName(sightings) +
                                  "' is for the paper's strategies, not '" + s +
                                  "' (its forecast counts every mapped camera it passes)");
    }
  }
  adaptive.Validate();
  if (backends.empty()) throw std::invalid_argument("no back-ends given");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    throw std::invalid_argument("shard " + std::to_string(shard_index) + "/" +
                                std::to_string(shard_count) + " is not i/n with 0 <= i < n");
  }
  if (!(navigation_m >= 0.0)) throw std::invalid_argument("navigation_m must be >= 0");
  if ((world_class == "hospital" || world_class == "hospital_corridor") &&
      !std::filesystem::is_regular_file(shared_data / "stage_hospital" / "hospital.png")) {
    throw std::invalid_argument("the hospital world needs the Stage map: " +
                                (shared_data / "stage_hospital" / "hospital.png").string() +
                                " not found (set CAMNET_SHARED_DATA)");
  }
}

std::string ExploreWorldYaml(const ExploreStudyOptions& options, int size, int seed) {
  const std::string target = (options.source_dir / "config" / "target_paper.yaml").string();
  std::ostringstream y;
  y.precision(17);
  const std::string& c = options.world_class;
  if (c == "delaunay" || c == "complete") {
    const double extent = std::sqrt(50.0 * size);  // m: about 50 m^2 per node
    y << "name: " << c << size << "_seed" << seed << "\nseed: " << seed << "\ntarget: " << target
      << "\nworld:\n  type: random_graph\n  graph: " << c << "\n  nodes: " << size
      << "\n  extent: [" << extent << ", " << extent << "]\n  min_spacing: 5.0\n  seed: " << seed
      << "\n";
    return y.str();
  }
  if (c == "hospital_corridor") {
    // The same building, the cameras along its main corridor (y = 15.3 m, x from 8 to 122 m),
    // evenly spaced: a chain (docs/exploration.md, Worlds).
    y << "name: hospital_corridor" << size << "_seed" << seed << "\nseed: " << seed
      << "\ntarget: " << target << "\nworld:\n  type: floor_plan\n  image: "
      << (options.shared_data / "stage_hospital" / "hospital.png").string()
      << "\n  metres_per_pixel: [0.04493, 0.05051]\n  coarsen: 3\n  robot_radius: 0.3\n"
      << "  corridor_nodes: {count: " << size
      << ", from: [8.0, 15.3], to: [122.0, 15.3], min_clearance: 0.3, max_offset: 2.5}\n"
      << "  graph: delaunay\n  seed: " << seed << "\n";
    return y.str();
  }
  if (c == "hospital") {
    // hospital.png scaled as Stage's benchmark world ([140 60] m: 0.04493 x 0.05051 m/px),
    // 3 x 3 pixels merged for the path planner; the nodes reachable from the main corridor.
    y << "name: hospital" << size << "_seed" << seed << "\nseed: " << seed << "\ntarget: " << target
      << "\nworld:\n  type: floor_plan\n  image: "
      << (options.shared_data / "stage_hospital" / "hospital.png").string()
      << "\n  metres_per_pixel: [0.04493, 0.05051]\n  coarsen: 3\n  robot_radius: 0.3\n"
      << "  random_nodes: {count: " << size
      << ", min_spacing: 5.0, min_clearance: 0.8, seed: " << seed
      << ", region: [45.0, 15.3]}\n  graph: delaunay\n  seed: " << seed << "\n";
    return y.str();
  }
  if (c == "small_office" || c == "office") {
    const std::filesystem::path file =
        c == "office" ? options.source_dir / "config" / "office.yaml"
                      : options.source_dir / "datasets" / "small_office" / "scenario.yaml";
    std::ifstream in(file);
    if (!in) throw std::invalid_argument("cannot read " + file.string());
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();  // parsed with its own folder as the base (WorldBaseDir)
  }
  throw std::invalid_argument("unknown world class '" + c + "'");
}

std::vector<std::string> ExploreStudyDrivers(const ExploreStudyOptions& options,
                                             const std::string& strategy) {
  if (!ReadsBelief(strategy)) return {""};
  std::vector<std::string> drivers;
  for (Backend b : {Backend::kEkf, Backend::kSmoother}) {
    if (std::find(options.backends.begin(), options.backends.end(), b) != options.backends.end())
      drivers.push_back(BackendName(b));
  }
  return drivers;
}

ExploreStudyResult RunExploreStudy(const ExploreStudyOptions& options,
                                   const std::function<void(int, int)>& progress,
                                   const ExploreFunction& explore) {
  options.Validate();
  std::vector<std::pair<int, int>> jobs;  // (size, seed) of this shard
  int index = 0;
  for (int size : options.sizes) {
    for (int seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
      if (index++ % options.shard_count == options.shard_index) jobs.push_back({size, seed});
    }
  }
  const std::vector<ExploreStudyResult> per_job = RunSeeds<ExploreStudyResult>(
      static_cast<int>(jobs.size()), 0, options.threads,
      [&](int j) { return RunJob(options, jobs[j].first, jobs[j].second, explore); }, progress);
  ExploreStudyResult result;
  for (const ExploreStudyResult& job : per_job) {
    result.runs.insert(result.runs.end(), job.runs.begin(), job.runs.end());
    result.failures.insert(result.failures.end(), job.failures.begin(), job.failures.end());
  }
  return result;
}

ExploreStudySummary SummarizeExploreStudy(const std::vector<ExploreStudyRun>& runs) {
  ExploreStudySummary summary;
  // (world class, size, strategy, back-end) -> runs, in first-seen order.
  using Key = std::tuple<std::string, int, std::string, std::string>;
  std::vector<Key> order;
  std::map<Key, std::vector<const ExploreStudyRun*>> groups;
  for (const ExploreStudyRun& r : runs) {
    for (const auto& [backend, score] : r.scores) {
      const Key key{r.world_class, r.size, r.strategy, backend};
      if (groups.count(key) == 0) order.push_back(key);
      groups[key].push_back(&r);
    }
  }
  std::sort(order.begin(), order.end());
  for (const Key& key : order) {
    ExploreCell cell;
    std::tie(cell.world_class, cell.size, cell.strategy, cell.backend) = key;
    std::vector<double> area, distance, error, aligned, nav_error, nav_area, area_o, error_o;
    for (const ExploreStudyRun* r : groups.at(key)) {
      const ExploreStudyScore& s = r->scores.at(cell.backend);
      area.push_back(s.sigma3_area_m2_mean);
      distance.push_back(r->distance_m);
      error.push_back(s.camera_error_mean_m);
      aligned.push_back(s.camera_rmse_aligned_m);
      area_o.push_back(s.sigma3_area_origin_m2_mean);
      error_o.push_back(s.camera_error_origin_mean_m);
      nav_error.push_back(s.navigation_error_m);
      nav_area.push_back(s.navigation_sigma3_area_m2);
    }
    cell.runs = static_cast<int>(groups.at(key).size());
    cell.area = Interval(area);
    cell.distance = Interval(distance);
    cell.error = Interval(error);
    cell.error_min_m = FiniteMin(error);
    cell.error_max_m = FiniteMax(error);
    cell.rmse_aligned = Interval(aligned);
    cell.area_origin = Interval(area_o);
    cell.error_origin = Interval(error_o);
    cell.error_origin_min_m = FiniteMin(error_o);
    cell.error_origin_max_m = FiniteMax(error_o);
    cell.navigation_error = Interval(nav_error);
    cell.navigation_area = Interval(nav_area);
    summary.cells.push_back(cell);
  }
  // Fig. 10d: the error's growth with the size, per (world class, strategy, back-end).
  std::map<std::tuple<std::string, std::string, std::string>,
           std::vector<std::pair<double, double>>>
      points;
  std::map<std::tuple<std::string, std::string, std::string>, std::set<int>> sizes;
  for (const ExploreStudyRun& r : runs) {
    for (const auto& [backend, score] : r.scores) {
      if (!std::isfinite(score.camera_error_origin_mean_m)) continue;
      const auto key = std::make_tuple(r.world_class, r.strategy, backend);
      points[key].push_back({static_cast<double>(r.size), score.camera_error_origin_mean_m});
      sizes[key].insert(r.size);
    }
  }
  for (const auto& [key, xy] : points) {
    if (sizes.at(key).size() < 2 || xy.size() < 3) continue;
    const double n = static_cast<double>(xy.size());
    double mx = 0.0, my = 0.0;
    for (const auto& [x, y] : xy) {
      mx += x / n;
      my += y / n;
    }
    double sxx = 0.0, sxy = 0.0;
    for (const auto& [x, y] : xy) {
      sxx += (x - mx) * (x - mx);
      sxy += (x - mx) * (y - my);
    }
    ErrorGrowth g;
    std::tie(g.world_class, g.strategy, g.backend) = key;
    g.runs = static_cast<int>(xy.size());
    g.slope_m_per_node = sxy / sxx;
    g.intercept_m = my - g.slope_m_per_node * mx;
    double sse = 0.0;
    for (const auto& [x, y] : xy) {
      const double e = y - (g.intercept_m + g.slope_m_per_node * x);
      sse += e * e;
    }
    const double se = std::sqrt(sse / (n - 2.0) / sxx);
    const double t = StudentTQuantile(0.975, n - 2.0);
    g.slope_lower = g.slope_m_per_node - t * se;
    g.slope_upper = g.slope_m_per_node + t * se;
    summary.growth.push_back(g);
  }
  return summary;
}

}  // namespace camnet
