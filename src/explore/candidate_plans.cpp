#include "camnet/explore/candidate_plans.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "camnet/geometry/pose3.h"

namespace camnet {
namespace {

Route Concat(Route a, const Route& b) {
  a.edges.insert(a.edges.end(), b.edges.begin(), b.edges.end());
  a.length_m += b.length_m;
  a.to = b.to;
  return a;
}

// node -> the mapped camera found there (the smallest id when several).
std::map<int, int> CameraAtNode(const ExplorationState& state) {
  std::map<int, int> out;
  for (const auto& [cam, node] : state.camera_node) out.try_emplace(node, cam);
  return out;
}

// The `count` nodes of `nodes` nearest to `from` over known edges (ties by id), `from` left out.
std::vector<int> Nearest(const ExplorationGraph& graph, int from, std::vector<int> nodes,
                         int count) {
  const std::map<int, double> dist = graph.DistancesFrom(from);
  std::vector<std::pair<double, int>> ranked;
  for (int node : nodes) {
    const auto d = dist.find(node);
    if (node != from && d != dist.end()) ranked.emplace_back(d->second, node);
  }
  std::sort(ranked.begin(), ranked.end());
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(ranked.size()) && k < count; ++k) {
    out.push_back(ranked[k].second);
  }
  return out;
}

}  // namespace

CandidatePlanner::CandidatePlanner(std::shared_ptr<const TargetModel> target,
                                   const AdaptiveOptions& options)
    : target_(std::move(target)), options_(options) {}

std::optional<Pose2> CandidatePlanner::PlacePose(const ExplorationState& state,
                                                 const BeliefSnapshot& now, int node) const {
  const std::map<int, int> at = CameraAtNode(state);
  const auto cam = at.find(node);
  const auto rel = state.node_in_camera.find(node);
  if (cam != at.end() && rel != state.node_in_camera.end()) {
    const int i = now.IndexOf(cam->second);
    if (i >= 0) return ProjectToPose2(Compose(now.T_world_cam[i], rel->second));
  }
  const auto pose = state.node_pose.find(node);
  if (pose != state.node_pose.end()) return pose->second;
  return std::nullopt;
}

const VisitNoise* CandidatePlanner::Noise(const ExplorationState& state, int cam) const {
  const auto cached = noise_.find(cam);
  if (cached != noise_.end()) return cached->second ? &*cached->second : nullptr;
  std::optional<VisitNoise> noise;
  const auto intrinsics = state.intrinsics.find(cam);
  const auto node = state.camera_node.find(cam);
  if (intrinsics != state.intrinsics.end() && node != state.camera_node.end()) {
    const auto rel = state.node_in_camera.find(node->second);
    if (rel != state.node_in_camera.end()) {
      noise = PredictVisitNoise(intrinsics->second.camera, intrinsics->second.covariance, *target_,
                                rel->second, options_.pixel_sigma_px);
    }
  }
  const auto& stored = noise_.emplace(cam, noise).first->second;
  return stored ? &*stored : nullptr;
}

std::optional<NewCameraModel> CandidatePlanner::NewCamera(const ExplorationState& state,
                                                          const BeliefSnapshot& now) const {
  // The latest mapped camera with a known place and noise stands for the next one.
  for (auto it = now.cams.rbegin(); it != now.cams.rend(); ++it) {
    const VisitNoise* noise = Noise(state, *it);
    const auto node = state.camera_node.find(*it);
    if (noise == nullptr || node == state.camera_node.end()) continue;
    return NewCameraModel{state.node_in_camera.at(node->second), *noise};
  }
  return std::nullopt;
}

std::vector<Route> CandidatePlanner::Arrivals(const ExplorationState& state, int from,
                                              int v) const {
  std::vector<Route> out;
  for (const EdgeAtNode& e : state.graph.EdgesAt(v)) {
    if (!state.graph.Explored(e.edge)) continue;
    const int u = state.graph.OtherEnd(e.edge, v);
    std::optional<Route> route = state.graph.ShortestRoute(from, u);
    if (!route) continue;
    route->edges.push_back(e.edge);
    route->length_m += state.graph.Length(e.edge);
    route->to = v;
    out.push_back(*route);
  }
  // The shortest few: on a complete graph every mapped neighbour is a direction, and the
  // candidates would grow as n^2.
  std::stable_sort(out.begin(), out.end(),
                   [](const Route& a, const Route& b) { return a.length_m < b.length_m; });
  if (static_cast<int>(out.size()) > options_.arrivals) out.resize(options_.arrivals);
  return out;
}

std::vector<CandidatePlan> CandidatePlanner::ExplorationCandidates(const ExplorationState& state,
                                                                   const BeliefSnapshot&) const {
  std::vector<CandidatePlan> out;
  const std::vector<int> frontiers =
      Nearest(state.graph, state.node, state.graph.Frontiers(), options_.frontiers);
  std::vector<int> fronts = frontiers;
  if (state.graph.UnexploredEdges(state.node).size() > 0) {
    fronts.insert(fronts.begin(), state.node);  // where the robot stands counts too
    if (static_cast<int>(fronts.size()) > options_.frontiers) fronts.pop_back();
  }
  std::vector<int> camera_nodes;
  for (const auto& [node, cam] : CameraAtNode(state)) camera_nodes.push_back(node);

  // Partial routes through mapped cameras, each ending at a camera node.
  struct Partial {
    Route route;
    int stops = 0;
    std::string via;
  };
  std::vector<Partial> partials = {Partial{Route{state.node, state.node, {}, 0.0}, 0, ""}};
  for (int level = 1; level < options_.horizon; ++level) {
    std::vector<Partial> next;
    for (const Partial& p : partials) {
      if (p.stops != level - 1) continue;
      for (int v : Nearest(state.graph, p.route.to, camera_nodes, options_.detour_cameras)) {
        for (const Route& arrival : Arrivals(state, p.route.to, v)) {
          next.push_back(
              Partial{Concat(p.route, arrival), p.stops + 1,
                      p.via + " node " + std::to_string(v) + " (from " +
                          std::to_string(arrival.edges.size() > 0
                                             ? state.graph.OtherEnd(arrival.edges.back(), v)
                                             : v) +
                          ")"});
        }
      }
    }
    partials.insert(partials.end(), next.begin(), next.end());
  }
  for (int f : fronts) {
    const std::vector<EdgeAtNode> unexplored = state.graph.UnexploredEdges(f);
    if (unexplored.empty()) continue;
    const EdgeAtNode edge = unexplored.front();
    for (const Partial& p : partials) {
      const std::optional<Route> to_f = state.graph.ShortestRoute(p.route.to, f);
      if (!to_f) continue;
      CandidatePlan c;
      c.route = Concat(p.route, *to_f);
      c.route.edges.push_back(edge.edge);
      c.route.length_m += edge.length_m;
      c.stops = p.stops;
      c.explores = true;
      c.reason = (p.stops > 0 ? "via" + p.via + ", " : std::string()) + "explore edge " +
                 std::to_string(edge.edge) + " at node " + std::to_string(f);
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::vector<CandidatePlan> CandidatePlanner::RevisitCandidates(const ExplorationState& state,
                                                               const BeliefSnapshot&) const {
  std::vector<CandidatePlan> out;
  for (const auto& [node, cam] : CameraAtNode(state)) {
    for (const Route& r : Arrivals(state, state.node, node)) {
      CandidatePlan c;
      c.route = r;
      c.stops = 1;
      c.reason = "revisit node " + std::to_string(node) + " from node " +
                 std::to_string(state.graph.OtherEnd(r.edges.back(), node));
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::vector<PlanLeg> CandidatePlanner::Legs(const ExplorationState& state,
                                            const BeliefSnapshot& now,
                                            const CandidatePlan& plan) const {
  const std::map<int, int> at = CameraAtNode(state);
  const bool cameras_left =
      state.network_size <= 0 || static_cast<int>(state.camera_node.size()) < state.network_size;
  std::vector<PlanLeg> legs;
  int a = plan.route.from;
  std::optional<Pose2> pa = now.robot;
  double heading = now.robot.theta;
  for (int edge : plan.route.edges) {
    PlanLeg leg;
    leg.length_m = state.graph.Length(edge);
    if (!state.graph.Explored(edge)) {
      leg.turn_rad = options_.unknown_turn_rad;
      leg.new_camera = cameras_left;
      legs.push_back(leg);
      break;  // nothing is known beyond an unexplored edge
    }
    const int b = state.graph.OtherEnd(edge, a);
    const std::optional<Pose2> pb = PlacePose(state, now, b);
    if (pa && pb) {
      const double dir = std::atan2(pb->y - pa->y, pb->x - pa->x);
      leg.turn_rad = WrapAngle(dir - heading);
      heading = dir;
      leg.end_pose = Pose2{pb->x, pb->y, dir};
    } else {
      leg.turn_rad = options_.unknown_turn_rad;
    }
    const auto cam = at.find(b);
    if (cam != at.end() && now.IndexOf(cam->second) >= 0) {
      if (const VisitNoise* noise = Noise(state, cam->second)) {
        leg.camera = cam->second;
        leg.noise = *noise;
      }
    }
    legs.push_back(leg);
    a = b;
    pa = pb;
  }
  return legs;
}

BeliefSnapshot CandidatePlanner::Forecast(const ExplorationState& state, const BeliefSnapshot& now,
                                          const CandidatePlan& plan, bool irreducible) const {
  std::vector<PlanLeg> legs = Legs(state, now, plan);
  const std::optional<NewCameraModel> model = NewCamera(state, now);
  if (!model) {
    for (PlanLeg& leg : legs) leg.new_camera = false;
  }
  PredictionOptions options = options_.prediction;
  options.shared_error_irreducible = options.shared_error_irreducible || irreducible;
  const std::vector<Mat6> bias =
      options.shared_error_irreducible ? CameraBiases(state, now) : std::vector<Mat6>{};
  return PredictPlan(now, legs, options, model ? &*model : nullptr, bias);
}

std::vector<Mat6> CandidatePlanner::CameraBiases(const ExplorationState& state,
                                                 const BeliefSnapshot& now) const {
  std::vector<Mat6> bias;
  for (int i = 0; i < now.NumCameras(); ++i) {
    const VisitNoise* noise = Noise(state, now.cams[i]);
    const auto node = state.camera_node.find(now.cams[i]);
    bias.push_back(noise == nullptr || node == state.camera_node.end()
                       ? Mat6::Zero()
                       : CameraBiasCovariance(now.T_world_cam[i],
                                              state.node_in_camera.at(node->second),
                                              noise->shared));
  }
  return bias;
}

}  // namespace camnet
