// The exploration study's JSON (camnet/experiment/explore_study.h): writing a study, reading one
// back, and joining the shards of one study.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "camnet/config/config_error.h"
#include "camnet/experiment/explore_study.h"

namespace camnet {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kJsonNaN = std::numeric_limits<double>::quiet_NaN();

Json JsonNumber(double v) { return std::isfinite(v) ? Json(v) : Json(); }
double ReadNumber(const Json& j) { return j.is_null() ? kJsonNaN : j.get<double>(); }

Json ScoreJson(const ExploreStudyScore& s) {
  Json cameras = Json::array();
  for (const ExploreStudyCamera& c : s.cameras) {
    cameras.push_back({c.cam, c.x, c.y, c.truth_x, c.truth_y, c.cov_xx, c.cov_xy, c.cov_yy,
                       JsonNumber(c.error_m)});
  }
  return Json{{"cameras_mapped", s.cameras_mapped},
              {"sigma3_area_m2_mean", JsonNumber(s.sigma3_area_m2_mean)},
              {"camera_error_mean_m", JsonNumber(s.camera_error_mean_m)},
              {"camera_error_max_m", JsonNumber(s.camera_error_max_m)},
              {"camera_position_rmse_m", JsonNumber(s.camera_rmse_m)},
              {"camera_position_rmse_aligned_m", JsonNumber(s.camera_rmse_aligned_m)},
              {"sigma3_area_origin_frame_m2_mean", JsonNumber(s.sigma3_area_origin_m2_mean)},
              {"camera_error_origin_frame_mean_m", JsonNumber(s.camera_error_origin_mean_m)},
              {"navigation_error_m", JsonNumber(s.navigation_error_m)},
              {"navigation_sigma3_area_m2", JsonNumber(s.navigation_sigma3_area_m2)},
              {"cameras", cameras}};
}

ExploreStudyScore ScoreFrom(const Json& j) {
  ExploreStudyScore s;
  s.cameras_mapped = j.at("cameras_mapped").get<int>();
  s.sigma3_area_m2_mean = ReadNumber(j.at("sigma3_area_m2_mean"));
  s.camera_error_mean_m = ReadNumber(j.at("camera_error_mean_m"));
  s.camera_error_max_m = ReadNumber(j.at("camera_error_max_m"));
  s.camera_rmse_m = ReadNumber(j.at("camera_position_rmse_m"));
  s.camera_rmse_aligned_m = ReadNumber(j.at("camera_position_rmse_aligned_m"));
  s.sigma3_area_origin_m2_mean = ReadNumber(j.at("sigma3_area_origin_frame_m2_mean"));
  s.camera_error_origin_mean_m = ReadNumber(j.at("camera_error_origin_frame_mean_m"));
  s.navigation_error_m = ReadNumber(j.at("navigation_error_m"));
  s.navigation_sigma3_area_m2 = ReadNumber(j.at("navigation_sigma3_area_m2"));
  for (const Json& c : j.at("cameras")) {
    s.cameras.push_back({c.at(0).get<int>(), c.at(1).get<double>(), c.at(2).get<double>(),
                         c.at(3).get<double>(), c.at(4).get<double>(), c.at(5).get<double>(),
                         c.at(6).get<double>(), c.at(7).get<double>(), ReadNumber(c.at(8))});
  }
  return s;
}

Json ExploreRunJson(const ExploreStudyRun& r, bool with_timing) {
  Json j{{"world_class", r.world_class},
         {"size", r.size},
         {"seed", r.seed},
         {"strategy", r.strategy},
         {"cameras_total", r.cameras_total},
         {"decisions", r.decisions},
         {"distance_m", r.distance_m}};
  if (!r.driven_by.empty()) {
    j["driven_by"] = r.driven_by;
    ForecastSummary forecast = r.forecast;
    for (const auto& [key, value] : ForecastRatioFields(&forecast)) j[key] = JsonNumber(*value);
    for (const auto& [key, value] : ForecastUngatedFields(&forecast)) j[key] = JsonNumber(*value);
    j["forecast_gated_plans"] = r.forecast.gated_plans;
    j["verdict"] = r.verdict;
  }
  if (with_timing) {
    j["planner_seconds_mean"] = JsonNumber(r.planner_seconds_mean);
    j["planner_seconds_max"] = r.planner_seconds_max;
    j["run_seconds"] = r.run_seconds;
  }
  for (const auto& [backend, score] : r.scores) j["scores"][backend] = ScoreJson(score);
  if (!r.nodes.empty()) {
    j["nodes"] = r.nodes;
    j["edges"] = r.edges;
  }
  return j;
}

ExploreStudyRun RunFrom(const Json& j) {
  ExploreStudyRun r;
  r.world_class = j.at("world_class").get<std::string>();
  r.size = j.at("size").get<int>();
  r.seed = j.at("seed").get<int>();
  r.strategy = j.at("strategy").get<std::string>();
  r.cameras_total = j.at("cameras_total").get<int>();
  r.decisions = j.at("decisions").get<int>();
  r.distance_m = j.at("distance_m").get<double>();
  if (j.contains("driven_by")) {
    r.driven_by = j["driven_by"].get<std::string>();
    for (const auto& [key, value] : ForecastRatioFields(&r.forecast)) {
      *value = ReadNumber(j.at(key));
    }
    // Studies written before 2026-12-25 have no split by gating: NaN, and -1 plans.
    for (const auto& [key, value] : ForecastUngatedFields(&r.forecast)) {
      *value = j.contains(key) ? ReadNumber(j[key]) : kJsonNaN;
    }
    r.forecast.gated_plans = j.value("forecast_gated_plans", -1);
    r.verdict = j.value("verdict", "");
  }
  r.planner_seconds_mean =
      j.contains("planner_seconds_mean") ? ReadNumber(j["planner_seconds_mean"]) : kJsonNaN;
  r.planner_seconds_max = j.value("planner_seconds_max", kJsonNaN);
  r.run_seconds = j.value("run_seconds", kJsonNaN);
  for (const auto& [backend, score] : j.at("scores").items()) r.scores[backend] = ScoreFrom(score);
  if (j.contains("nodes")) {
    r.nodes = j["nodes"].get<std::vector<std::array<double, 2>>>();
    r.edges = j["edges"].get<std::vector<std::array<int, 2>>>();
  }
  return r;
}

Json FailureJson(const ExploreStudyFailure& f) {
  Json j{
      {"world_class", f.world_class}, {"size", f.size}, {"seed", f.seed}, {"strategy", f.strategy}};
  if (!f.driven_by.empty()) j["driven_by"] = f.driven_by;
  j["error"] = f.error;
  return j;
}

ExploreStudyFailure FailureFrom(const Json& j) {
  return {j.at("world_class").get<std::string>(),
          j.at("size").get<int>(),
          j.at("seed").get<int>(),
          j.at("strategy").get<std::string>(),
          j.value("driven_by", std::string()),
          j.at("error").get<std::string>()};
}

Json AdaptiveJson(const AdaptiveOptions& a) {
  return Json{{"criterion", InformationCriterionName(a.criterion)},
              {"lambda_start", a.lambda_start},
              {"lambda_end", a.lambda_end},
              {"lambda_relative", a.lambda_relative},
              {"horizon", a.horizon},
              {"frontiers", a.frontiers},
              {"detour_cameras", a.detour_cameras},
              {"arrivals", a.arrivals},
              {"robot_sigma_cap_m", a.robot_sigma_cap_m},
              {"bound_sigma3_m", a.bound_sigma3_m},
              {"images_per_visit", a.prediction.images_per_visit},
              {"shared_error_irreducible", a.prediction.shared_error_irreducible}};
}

AdaptiveOptions AdaptiveFrom(const Json& j) {
  AdaptiveOptions a;
  a.criterion = ParseInformationCriterion(j.at("criterion").get<std::string>());
  a.lambda_start = j.at("lambda_start").get<double>();
  a.lambda_end = j.at("lambda_end").get<double>();
  a.lambda_relative = j.value("lambda_relative", false);
  a.horizon = j.at("horizon").get<int>();
  a.frontiers = j.at("frontiers").get<int>();
  a.detour_cameras = j.at("detour_cameras").get<int>();
  a.arrivals = j.value("arrivals", AdaptiveOptions{}.arrivals);
  a.robot_sigma_cap_m = j.at("robot_sigma_cap_m").get<double>();
  a.bound_sigma3_m = j.at("bound_sigma3_m").get<double>();
  a.prediction.images_per_visit = j.at("images_per_visit").get<int>();
  a.prediction.shared_error_irreducible = j.value("shared_error_irreducible", false);
  return a;
}

Json IntervalJson(const MeanInterval& m) {
  return Json{{"mean", JsonNumber(m.mean)},
              {"lower", JsonNumber(m.lower)},
              {"upper", JsonNumber(m.upper)},
              {"n", m.count}};
}

// Order of a run (or failed run) as one process runs them: size, seed, then the strategies'
// order, then the back-end that drives it.
template <typename Run>
auto JobKey(const Run& r, const std::vector<std::string>& strategies) {
  const auto it = std::find(strategies.begin(), strategies.end(), r.strategy);
  return std::make_tuple(r.size, r.seed, static_cast<int>(it - strategies.begin()),
                         r.driven_by == "smoother" ? 1 : 0);
}

}  // namespace

std::string ExploreStudyJson(const ExploreStudyOptions& options, const ExploreStudyResult& result,
                             bool with_timing) {
  const std::vector<ExploreStudyRun>& runs = result.runs;
  Json j;
  j["format"] = "camnet-explore-study";
  j["version"] = 1;
  std::vector<std::string> backends;
  for (Backend b : options.backends) backends.push_back(BackendName(b));
  j["options"] = {
      {"world_class", options.world_class},
      {"sizes", options.sizes},
      {"seeds", options.seeds},
      {"first_seed", options.first_seed},
      {"strategies", options.strategies},
      {"backends", backends},
      {"config_file", options.config_file},
      {"knowledge", options.building_map ? "map" : "edges"},
      {"sightings", SightingsName(options.sightings)},
      {"navigation_m", options.navigation_m},
      {"adaptive", AdaptiveJson(options.adaptive)},
      {"shard", std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count)}};
  const ExploreStudySummary summary = SummarizeExploreStudy(runs);
  Json cells = Json::array();
  for (const ExploreCell& c : summary.cells) {
    cells.push_back({{"world_class", c.world_class},
                     {"size", c.size},
                     {"strategy", c.strategy},
                     {"backend", c.backend},
                     {"runs", c.runs},
                     {"sigma3_area_m2", IntervalJson(c.area)},
                     {"distance_m", IntervalJson(c.distance)},
                     {"camera_error_m", IntervalJson(c.error)},
                     {"camera_error_min_m", JsonNumber(c.error_min_m)},
                     {"camera_error_max_m", JsonNumber(c.error_max_m)},
                     {"camera_rmse_aligned_m", IntervalJson(c.rmse_aligned)},
                     {"sigma3_area_origin_frame_m2", IntervalJson(c.area_origin)},
                     {"camera_error_origin_frame_m", IntervalJson(c.error_origin)},
                     {"camera_error_origin_frame_min_m", JsonNumber(c.error_origin_min_m)},
                     {"camera_error_origin_frame_max_m", JsonNumber(c.error_origin_max_m)},
                     {"navigation_error_m", IntervalJson(c.navigation_error)},
                     {"navigation_sigma3_area_m2", IntervalJson(c.navigation_area)}});
  }
  j["summary"]["cells"] = cells;
  Json growth = Json::array();
  for (const ErrorGrowth& g : summary.growth) {
    growth.push_back({{"world_class", g.world_class},
                      {"strategy", g.strategy},
                      {"backend", g.backend},
                      {"runs", g.runs},
                      {"slope_m_per_node", g.slope_m_per_node},
                      {"slope_interval", {g.slope_lower, g.slope_upper}},
                      {"intercept_m", g.intercept_m}});
  }
  j["summary"]["error_growth"] = growth;
  Json all = Json::array();
  for (const ExploreStudyRun& r : runs) all.push_back(ExploreRunJson(r, with_timing));
  j["runs"] = all;
  Json failed = Json::array();
  for (const ExploreStudyFailure& f : result.failures) failed.push_back(FailureJson(f));
  j["failed_runs"] = failed;
  return j.dump(1) + "\n";
}

ExploreStudyFile ReadExploreStudy(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open file");
  try {
    const Json j = Json::parse(in);
    if (!j.is_object() || j.value("format", "") != "camnet-explore-study") {
      throw ConfigError(file.string() + ": not a camnet explore study (key 'format')");
    }
    ExploreStudyFile study;
    study.file = file;
    const Json& o = j.at("options");
    ExploreStudyOptions& options = study.options;
    options.world_class = o.at("world_class").get<std::string>();
    options.sizes = o.at("sizes").get<std::vector<int>>();
    options.seeds = o.at("seeds").get<int>();
    options.first_seed = o.at("first_seed").get<int>();
    options.strategies = o.at("strategies").get<std::vector<std::string>>();
    options.backends.clear();
    for (const std::string& b : o.at("backends").get<std::vector<std::string>>()) {
      options.backends.push_back(ParseBackend(b));
    }
    options.config_file = o.at("config_file").get<std::string>();
    const std::string knowledge = o.at("knowledge").get<std::string>();
    if (knowledge != "map" && knowledge != "edges") {
      throw ConfigError(file.string() + ": options.knowledge '" + knowledge +
                        "' is neither 'map' nor 'edges'");
    }
    options.building_map = knowledge == "map";
    // Studies written before the key existed saw the robot everywhere.
    options.sightings = ParseSightings(o.value("sightings", std::string("all")));
    options.navigation_m = o.at("navigation_m").get<double>();
    if (o.contains("adaptive")) options.adaptive = AdaptiveFrom(o["adaptive"]);
    const std::string shard = o.at("shard").get<std::string>();
    char slash = 0;
    std::istringstream shard_in(shard);
    if (!(shard_in >> options.shard_index >> slash >> options.shard_count) || slash != '/' ||
        options.shard_count < 1 || options.shard_index < 0 ||
        options.shard_index >= options.shard_count) {
      throw ConfigError(file.string() + ": options.shard '" + shard + "' is not i/n");
    }
    for (const Json& r : j.at("runs")) study.result.runs.push_back(RunFrom(r));
    // Studies written before 2026-12-25 have no key: a failed run ended the whole study.
    if (j.contains("failed_runs")) {
      for (const Json& f : j["failed_runs"]) study.result.failures.push_back(FailureFrom(f));
    }
    return study;
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(file.string() + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file.string() + ": " + e.what());
  }
}

ExploreStudyFile MergeExploreStudyShards(const std::vector<ExploreStudyFile>& shards) {
  if (shards.empty()) throw std::invalid_argument("no shards to merge");
  const ExploreStudyOptions& first = shards.front().options;
  const auto same_study = [&](const ExploreStudyOptions& o) {
    return o.world_class == first.world_class && o.sizes == first.sizes && o.seeds == first.seeds &&
           o.first_seed == first.first_seed && o.strategies == first.strategies &&
           o.backends == first.backends && o.config_file == first.config_file &&
           o.building_map == first.building_map && o.sightings == first.sightings &&
           o.navigation_m == first.navigation_m && o.shard_count == first.shard_count;
  };
  // The job index of a (size, seed), as RunExploreStudy numbers them.
  std::map<std::pair<int, int>, int> job_index;
  int index = 0;
  for (int size : first.sizes) {
    for (int seed = first.first_seed; seed < first.first_seed + first.seeds; ++seed) {
      job_index[{size, seed}] = index++;
    }
  }
  std::set<int> shard_seen;
  std::set<std::tuple<int, int, std::string, std::string>> run_seen;
  ExploreStudyFile merged;
  merged.file = "merged";
  merged.options = first;
  merged.options.shard_index = 0;
  merged.options.shard_count = 1;
  // A run or a failed run, checked to be one of this shard's and not seen before.
  const auto take = [&](const ExploreStudyFile& shard, const auto& r, const char* what) {
    const std::string name = shard.file.string();
    const std::string which = std::string(what) + " of size " + std::to_string(r.size) + ", seed " +
                              std::to_string(r.seed) + ", " + r.strategy +
                              (r.driven_by.empty() ? "" : " (" + r.driven_by + "-driven)");
    const auto job = job_index.find({r.size, r.seed});
    const bool known = job != job_index.end() && r.world_class == first.world_class &&
                       std::find(first.strategies.begin(), first.strategies.end(), r.strategy) !=
                           first.strategies.end();
    const std::vector<std::string> drivers =
        known ? ExploreStudyDrivers(first, r.strategy) : std::vector<std::string>{};
    if (!known || job->second % first.shard_count != shard.options.shard_index ||
        std::find(drivers.begin(), drivers.end(), r.driven_by) == drivers.end()) {
      throw std::invalid_argument(name + ": the " + which + " is not a job of this shard");
    }
    if (!run_seen.insert({r.size, r.seed, r.strategy, r.driven_by}).second) {
      throw std::invalid_argument(name + ": the " + which + " appears twice");
    }
  };
  for (const ExploreStudyFile& shard : shards) {
    const std::string name = shard.file.string();
    if (!same_study(shard.options)) {
      throw std::invalid_argument(name + ": its options differ from " +
                                  shards.front().file.string() +
                                  "'s: not a shard of the same study");
    }
    if (!shard_seen.insert(shard.options.shard_index).second) {
      throw std::invalid_argument(name + ": shard " + std::to_string(shard.options.shard_index) +
                                  "/" + std::to_string(first.shard_count) + " given twice");
    }
    for (const ExploreStudyRun& r : shard.result.runs) {
      take(shard, r, "run");
      merged.result.runs.push_back(r);
    }
    for (const ExploreStudyFailure& f : shard.result.failures) {
      take(shard, f, "failed run");
      merged.result.failures.push_back(f);
    }
  }
  for (int i = 0; i < first.shard_count; ++i) {
    if (shard_seen.count(i) == 0) {
      throw std::invalid_argument("shard " + std::to_string(i) + "/" +
                                  std::to_string(first.shard_count) + " is missing");
    }
  }
  std::size_t expected = 0;
  for (const std::string& strategy : first.strategies) {
    expected += job_index.size() * ExploreStudyDrivers(first, strategy).size();
  }
  const std::size_t held = merged.result.runs.size() + merged.result.failures.size();
  if (held != expected) {
    throw std::invalid_argument("the shards hold " + std::to_string(held) +
                                " runs (failed ones included) of the study's " +
                                std::to_string(expected));
  }
  const auto in_order = [&](const auto& a, const auto& b) {
    return JobKey(a, first.strategies) < JobKey(b, first.strategies);
  };
  std::stable_sort(merged.result.runs.begin(), merged.result.runs.end(), in_order);
  std::stable_sort(merged.result.failures.begin(), merged.result.failures.end(), in_order);
  return merged;
}

}  // namespace camnet
