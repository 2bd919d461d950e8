// The paper's three strategies (Rekleitis, Meger & Dudek 2006, Sec. 5): Depth-first, and
// Return-to-Nearest / Return-to-Origin, which after each new camera go back to relocalize.

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "camnet/explore/strategy.h"

namespace camnet {

std::optional<Plan> PlanToNearestFrontier(const ExplorationState& state, int anchor) {
  const std::map<int, double> dist = state.graph.DistancesFrom(anchor);
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int node : state.graph.Frontiers()) {
    const auto d = dist.find(node);
    if (d != dist.end() && d->second < best_d) {  // ascending ids: ties keep the smallest
      best_d = d->second;
      best = node;
    }
  }
  if (best < 0) return std::nullopt;
  Plan plan;
  plan.route = *state.graph.ShortestRoute(state.node, best);
  const EdgeAtNode next = state.graph.UnexploredEdges(best).front();
  plan.route.edges.push_back(next.edge);
  plan.route.length_m += next.length_m;
  plan.reason = best == state.node ? "explore edge " + std::to_string(next.edge)
                                   : "back to node " + std::to_string(best) + ", explore edge " +
                                         std::to_string(next.edge);
  return plan;
}

namespace {

// Never goes back on purpose: always on to the nearest unexplored edge.
class DepthFirst final : public Strategy {
 public:
  std::string name() const override { return "depth"; }
  std::optional<Plan> Next(const ExplorationState& state, const Estimator&) override {
    return PlanToNearestFrontier(state, state.node);
  }
};

// After mapping a new camera, first to a mapped camera's node (the nearest other one, or the
// origin's), then on.
class ReturnTo final : public Strategy {
 public:
  explicit ReturnTo(bool to_origin) : to_origin_(to_origin) {}
  std::string name() const override { return to_origin_ ? "origin" : "nearest"; }
  std::optional<Plan> Next(const ExplorationState& state, const Estimator&) override {
    if (state.new_camera) {
      // Exploration goes on from where this camera was found, after the return.
      anchor_ = state.node;
      if (const std::optional<Plan> back = Return(state)) return back;
    }
    return PlanToNearestFrontier(state, anchor_.value_or(state.node));
  }

 private:
  std::optional<Plan> Return(const ExplorationState& state) const {
    const int cam = *state.new_camera;
    int target = -1;
    if (to_origin_) {
      target = state.origin_node;
    } else {
      const std::map<int, double> dist = state.graph.DistancesFrom(state.node);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [other, node] : state.camera_node) {
        if (other == cam || node == state.node) continue;
        const auto d = dist.find(node);
        if (d != dist.end() && d->second < best) {
          best = d->second;
          target = node;
        }
      }
    }
    if (target < 0 || target == state.node) return std::nullopt;
    const std::optional<Route> route = state.graph.ShortestRoute(state.node, target);
    if (!route) return std::nullopt;
    Plan plan;
    plan.route = *route;
    plan.reason = "relocalize at node " + std::to_string(target);
    return plan;
  }

  bool to_origin_;
  std::optional<int> anchor_;  // where the latest camera was found
};

}  // namespace

const std::vector<std::string>& HeuristicStrategyNames() {
  static const std::vector<std::string> names = {"depth", "nearest", "origin"};
  return names;
}

std::unique_ptr<Strategy> MakeHeuristicStrategy(const std::string& name) {
  if (name == "depth") return std::make_unique<DepthFirst>();
  if (name == "nearest") return std::make_unique<ReturnTo>(false);
  if (name == "origin") return std::make_unique<ReturnTo>(true);
  throw std::invalid_argument("unknown strategy '" + name + "' (known: depth, nearest, origin)");
}

}  // namespace camnet
