#include "camnet/experiment/exploration_run.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "camnet/eval/nees.h"
#include "camnet/eval/origin_frame.h"
#include "camnet/experiment/sim_exploration_robot.h"
#include "camnet/experiment/study_statistics.h"
#include "camnet/target/target_config.h"
#include "camnet/world/grid_planner.h"

namespace camnet {
namespace {

using Json = nlohmann::ordered_json;

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(); }

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Shortest path over the world's graph (Dijkstra), as node ids from `from` to `to`.
std::vector<int> WorldPath(const CameraGraph& graph, int from, int to) {
  return graph.ShortestPath(from, to);
}

NavigationOutcome Navigate(const ExplorationWorld& world, double path_m, int origin,
                           SimExplorationRobot* robot, MappingSession* session) {
  const CameraGraph& graph = world.graph;
  // Back to the origin first (not part of the test).
  if (robot->Node() != origin) {
    robot->DriveThrough(graph.Polyline(WorldPath(graph, robot->Node(), origin)), *session);
  }
  // The goal: the node whose distance from the origin is closest to path_m.
  NavigationOutcome out;
  double best = std::numeric_limits<double>::infinity();
  for (int node = 0; node < static_cast<int>(graph.nodes.size()); ++node) {
    const std::vector<int> path = WorldPath(graph, origin, node);
    if (path.size() < 2) continue;
    const double length = PolylineLength(graph.Polyline(path));
    if (std::abs(length - path_m) < best) {
      best = std::abs(length - path_m);
      out.goal_node = node;
      out.path_m = length;
    }
  }
  const std::vector<Eigen::Vector2d> polyline =
      graph.Polyline(WorldPath(graph, origin, out.goal_node));
  robot->DriveThrough(std::vector<Eigen::Vector2d>(polyline.begin() + 1, polyline.end()), *session);
  const Estimator& ekf = session->Filter();
  const Pose2 truth = robot->simulator().pose();
  out.final_error_m = std::hypot(ekf.RobotPose().x - truth.x, ekf.RobotPose().y - truth.y);
  out.final_sigma3_area_m2 = EllipseArea3Sigma(ekf.RobotCovariance());
  return out;
}

}  // namespace

ForecastSummary SummarizeForecasts(const std::vector<DecisionRecord>& decisions) {
  std::vector<double> map_ratio, new_ratio, robot_ratio, reduction_ratio;
  std::vector<double> new_ungated, robot_ungated;
  int gated_plans = 0;
  for (const DecisionRecord& d : decisions) {
    const bool ungated = d.detections_gated == 0;
    if (std::isfinite(d.predicted_map_trace) && !ungated) ++gated_plans;
    if (std::isfinite(d.predicted_robot_trace) && d.predicted_robot_trace > 0.0) {
      robot_ratio.push_back(d.realized_robot_trace / d.predicted_robot_trace);
      if (ungated) robot_ungated.push_back(robot_ratio.back());
    }
    const double predicted_cut = d.map_trace_before - d.predicted_map_trace;
    if (std::isfinite(predicted_cut) && predicted_cut >= 0.01 * d.map_trace_before) {
      reduction_ratio.push_back((d.map_trace_before - d.realized_map_trace) / predicted_cut);
    }
    if (std::isfinite(d.predicted_map_trace) && d.predicted_map_trace > 0.0) {
      map_ratio.push_back(d.realized_map_trace / d.predicted_map_trace);
    }
    if (std::isfinite(d.predicted_new_trace) && d.predicted_new_trace > 0.0) {
      new_ratio.push_back(d.realized_new_trace / d.predicted_new_trace);
      if (ungated) new_ungated.push_back(new_ratio.back());
    }
  }
  ForecastSummary out;
  out.forecasts = static_cast<int>(map_ratio.size());
  out.map_ratio = Median(map_ratio);
  out.new_camera_ratio = Median(new_ratio);
  out.robot_ratio = Median(robot_ratio);
  out.reduction_ratio = Median(reduction_ratio);
  out.reductions = static_cast<int>(reduction_ratio.size());
  out.robot_ratio_ungated = Median(robot_ungated);
  out.new_camera_ratio_ungated = Median(new_ungated);
  out.gated_plans = gated_plans;
  return out;
}

std::vector<std::pair<const char*, double*>> ForecastRatioFields(ForecastSummary* s) {
  return {{"forecast_map_trace_ratio_median", &s->map_ratio},
          {"forecast_new_camera_trace_ratio_median", &s->new_camera_ratio},
          {"forecast_robot_trace_ratio_median", &s->robot_ratio},
          {"forecast_map_reduction_ratio_median", &s->reduction_ratio}};
}

std::vector<std::pair<const char*, double*>> ForecastUngatedFields(ForecastSummary* s) {
  return {{"forecast_new_camera_trace_ratio_median_ungated", &s->new_camera_ratio_ungated},
          {"forecast_robot_trace_ratio_median_ungated", &s->robot_ratio_ungated}};
}

int FirstMappedCamera(const MapEstimate& map) {
  int first = -1;
  std::int64_t t = 0;
  for (const CameraPoseEstimate& c : map.cameras) {
    if (first < 0 || c.t_added_ns < t) {
      first = c.cam;
      t = c.t_added_ns;
    }
  }
  return first;
}

OriginFrameMetrics OriginFrameOf(const GroundTruth& truth, const MapEstimate& map,
                                 const Eigen::MatrixXd& joint) {
  OriginFrameMetrics none;
  none.sigma3_area_m2_mean = none.position_rmse_m = std::numeric_limits<double>::quiet_NaN();
  if (map.cameras.empty() || joint.rows() != 6 * static_cast<int>(map.cameras.size())) {
    return none;  // no camera, or the covariances could not be computed
  }
  return ComputeOriginFrameMetrics(truth, map, joint, FirstMappedCamera(map));
}

const Eigen::MatrixXd& ExploreOutcome::MapJointCovariance() const {
  return results.smoother ? results.smoother->camera_joint_covariance
                          : results.ekf_camera_joint_covariance;
}

const MappingResults& ExploreOutcome::MapResults() const {
  return results.smoother ? results.smoother->run.results : results.ekf.results;
}

ExploreOutcome RunExploration(const ExplorationWorld& world, const ExploreOptions& options,
                              std::uint64_t seed,
                              const std::function<void(const DecisionRecord&)>& on_decision) {
  const auto start = std::chrono::steady_clock::now();
  const bool smoother = options.backend == Backend::kSmoother;
  SessionSetup setup;
  setup.name = world.scenario.name;
  setup.target = std::make_shared<const TargetModel>(LoadTarget(world.scenario.target_config));
  AdaptiveOptions adaptive = options.adaptive;
  adaptive.prediction.odometry = world.scenario.options.odometry_noise;
  adaptive.pixel_sigma_px = world.scenario.options.observation.pixel_sigma;
  std::unique_ptr<Strategy> strategy = MakeStrategy(options.strategy, setup.target, adaptive);
  if (options.loop.sightings != Sightings::kAll && strategy->NeedsBelief()) {
    throw std::invalid_argument(std::string("sightings '") + SightingsName(options.loop.sightings) +
                                "' is for the paper's strategies: strategy '" + options.strategy +
                                "' forecasts a sighting by every mapped camera it passes");
  }
  setup.initial_pose = world.start;
  setup.odometry_noise = world.scenario.options.odometry_noise;
  setup.pixel_sigma = world.scenario.options.observation.pixel_sigma;
  std::map<int, ImageSize> sizes;
  for (const WorldCamera& c : world.scenario.cameras) {
    sizes[c.id] = ImageSize{c.camera.width, c.camera.height};
  }
  // A camera's image size, as its images would tell it (the fast path has no image files).
  setup.image_size = [sizes](int cam) { return sizes.at(cam); };
  SessionOptions session_options;
  session_options.config = options.config;
  // The joint covariance of the cameras, for the map in the frame of its first camera.
  session_options.config.smoothing.joint_camera_covariance = true;
  session_options.ekf_joint_camera_covariance = true;
  // The belief a covariance-reading strategy decides on; the paper's three read none, so the
  // live smoother runs only for such a strategy (the map scored is the final refinement).
  session_options.live_smoother = smoother && strategy->NeedsBelief();
  MappingSession session(std::move(setup), session_options);

  SimExplorationRobot robot(world, seed, options.building_map);
  robot.Flush(session);
  ExploreOptions run_options = options;
  run_options.loop.smoother_belief = session_options.live_smoother;

  ExploreOutcome out;
  out.world = world.scenario.name;
  out.strategy = strategy->name();
  out.backend = BackendName(options.backend);
  out.seed = seed;
  out.knowledge = options.building_map ? "map" : "edges";
  out.sightings = SightingsName(options.loop.sightings);
  out.run = Explore(robot, session, *strategy, run_options.loop, on_decision);
  out.muted_detections = session.MutedDetections();
  out.results = session.Finish(smoother);
  out.truth = robot.Truth();
  if (options.navigation_m > 0.0) {
    out.navigation = Navigate(world, options.navigation_m, out.run.origin_node, &robot, &session);
  }
  out.cameras_total = static_cast<int>(world.scenario.cameras.size());
  out.distance_m = robot.DistanceDriven();
  const MapEstimate& map = out.MapResults().estimate;
  out.metrics = ComputeMapMetrics(*out.truth.groundtruth, map, &out.truth.odometry);
  out.origin_frame = OriginFrameOf(*out.truth.groundtruth, map, out.MapJointCovariance());
  std::vector<double> areas;
  for (const CameraMetrics& m : out.metrics.cameras) {
    CameraOutcome c;
    c.cam = m.cam;
    c.node = out.run.camera_node.count(m.cam) ? out.run.camera_node.at(m.cam) : -1;
    c.sigma3_area_m2 = m.ellipse_area_3sigma_m2;
    c.position_error_m = m.position_error_m;
    const CameraPoseEstimate* estimate = map.FindCamera(m.cam);
    c.T_world_cam = estimate->T_world_cam;
    c.covariance = estimate->covariance;
    out.cameras.push_back(c);
    areas.push_back(c.sigma3_area_m2);
  }
  out.camera_sigma3_area_m2_mean = FiniteMean(areas);
  std::vector<double> planner;
  for (const DecisionRecord& d : out.run.decisions) planner.push_back(d.planner_s);
  out.planner_seconds_mean = FiniteMean(planner);
  out.planner_seconds_max =
      planner.empty() ? 0.0 : *std::max_element(planner.begin(), planner.end());
  out.forecast = SummarizeForecasts(out.run.decisions);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::string ExploreJson(const ExploreOutcome& o, bool with_timing) {
  Json j;
  j["format"] = "camnet-explore";
  j["version"] = 1;
  j["world"] = o.world;
  j["strategy"] = o.strategy;
  j["backend"] = o.backend;
  j["seed"] = o.seed;
  j["knowledge"] = o.knowledge;
  j["sightings"] = o.sightings;
  j["muted_detections"] = o.muted_detections;
  j["distance_m"] = o.distance_m;
  j["camera_sigma3_area_m2_mean"] = Number(o.camera_sigma3_area_m2_mean);
  j["camera_position_rmse_m"] = Number(o.metrics.camera_position_rmse_m);
  j["camera_position_rmse_aligned_m"] = Number(o.metrics.camera_position_rmse_aligned_m);
  j["camera_sigma3_area_origin_frame_m2_mean"] = Number(o.origin_frame.sigma3_area_m2_mean);
  j["camera_position_rmse_origin_frame_m"] = Number(o.origin_frame.position_rmse_m);
  j["origin_camera"] = o.origin_frame.origin_cam;
  j["camera_position_max_m"] = Number(o.metrics.camera_position_max_m);
  j["robot_ate_m"] = Number(o.metrics.robot.ate_rmse_m);
  j["robot_ate_aligned_m"] = Number(o.metrics.robot.ate_aligned_rmse_m);
  j["cameras_mapped"] = o.cameras.size();
  j["cameras_total"] = o.cameras_total;
  j["decisions"] = o.run.decisions.size();
  j["origin_node"] = o.run.origin_node;
  j["stopped_by_limit"] = o.run.stopped_by_limit;
  j["verdict"] = o.run.verdict;
  j["forecasts"] = o.forecast.forecasts;
  ForecastSummary forecast = o.forecast;
  for (const auto& [key, value] : ForecastRatioFields(&forecast)) j[key] = Number(*value);
  j["forecast_reductions"] = o.forecast.reductions;
  for (const auto& [key, value] : ForecastUngatedFields(&forecast)) j[key] = Number(*value);
  j["forecast_gated_plans"] = o.forecast.gated_plans;
  if (with_timing) {
    j["planner_seconds_per_decision_mean"] = Number(o.planner_seconds_mean);
    j["planner_seconds_per_decision_max"] = o.planner_seconds_max;
    j["run_time_s"] = o.seconds;
  }
  Json cameras = Json::array();
  for (const CameraOutcome& c : o.cameras) {
    const Eigen::Vector3d t = c.T_world_cam.translation();
    Json cam{{"cam", c.cam},
             {"node", c.node},
             {"position", {t.x(), t.y(), t.z()}},
             {"covariance_xy", {c.covariance(0, 0), c.covariance(0, 1), c.covariance(1, 1)}},
             {"sigma3_area_m2", Number(c.sigma3_area_m2)},
             {"position_error_m", Number(c.position_error_m)}};
    for (const OriginFrameCamera& r : o.origin_frame.cameras) {
      if (r.cam != c.cam) continue;
      cam["sigma3_area_origin_frame_m2"] = Number(r.sigma3_area_m2);
      cam["position_error_origin_frame_m"] = Number(r.position_error_m);
    }
    cameras.push_back(cam);
  }
  j["cameras"] = cameras;
  Json decisions = Json::array();
  for (const DecisionRecord& d : o.run.decisions) {
    Json r{{"node", d.node},
           {"reason", d.reason},
           {"edges", d.edges},
           {"route_m", d.route_m},
           {"cameras_mapped", d.cameras_mapped},
           {"distance_m", d.distance_m},
           {"detections_accepted", d.detections_accepted},
           {"detections_gated", d.detections_gated}};
    if (std::isfinite(d.predicted_map_trace)) {
      r["map_trace_m2"] = Number(d.map_trace_before);
      r["predicted_map_trace_m2"] = Number(d.predicted_map_trace);
      r["realized_map_trace_m2"] = Number(d.realized_map_trace);
      r["predicted_new_camera_trace_m2"] = Number(d.predicted_new_trace);
      r["realized_new_camera_trace_m2"] = Number(d.realized_new_trace);
      r["predicted_robot_trace_m2"] = Number(d.predicted_robot_trace);
      r["realized_robot_trace_m2"] = Number(d.realized_robot_trace);
    }
    if (with_timing) r["planner_s"] = d.planner_s;
    decisions.push_back(r);
  }
  j["decision_log"] = decisions;
  if (o.navigation) {
    j["navigation"] = {{"path_m", o.navigation->path_m},
                       {"goal_node", o.navigation->goal_node},
                       {"final_error_m", o.navigation->final_error_m},
                       {"final_sigma3_area_m2", o.navigation->final_sigma3_area_m2}};
  }
  j["warnings"] = o.run.warnings;
  return j.dump(2) + "\n";
}

}  // namespace camnet
