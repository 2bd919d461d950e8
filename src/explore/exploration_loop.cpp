#include "camnet/explore/exploration_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

namespace camnet {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::set<int> MappedCameras(const MappingSession& session) {
  const std::vector<int> cams = session.Filter().Cameras();
  return std::set<int>(cams.begin(), cams.end());
}

// First arrival at a node: learn its edges, calibrate the camera that watches it (if any), and
// note the cameras the session has mapped since.
void Arrive(ExplorationRobot& robot, MappingSession& session, ExplorationState* state,
            ExplorationRun* run) {
  const int node = robot.Node();
  state->node = node;
  if (state->graph.Visited(node)) return;
  state->graph.Visit(node, robot.EdgesHere());
  const std::set<int> before = MappedCameras(session);
  std::string why;
  const bool calibrated = robot.CalibrateHere(session, &why);
  if (!calibrated && !why.empty()) {
    run->warnings.push_back("node " + std::to_string(node) + ": " + why);
  }
  for (int cam : MappedCameras(session)) {
    if (before.count(cam) != 0) continue;
    state->camera_node[cam] = node;
    run->camera_node[cam] = node;
    state->new_camera = cam;
  }
  if (calibrated && MappedCameras(session) == before) {
    for (const CameraStatus& c : session.Cameras()) {
      if (c.state == CameraState::kRefused && c.t_first_seen_ns > 0) {
        const std::string w = "camera " + std::to_string(c.cam) + " not mapped: " + c.message;
        if (std::find(run->warnings.begin(), run->warnings.end(), w) == run->warnings.end()) {
          run->warnings.push_back(w);
        }
      }
    }
  }
}

}  // namespace

void ExplorationOptions::Validate() const {
  if (max_decisions < 1) throw std::invalid_argument("ExplorationOptions: max_decisions < 1");
  if (!(max_distance_m > 0.0)) {
    throw std::invalid_argument("ExplorationOptions: max_distance_m must be > 0");
  }
}

ExplorationRun Explore(ExplorationRobot& robot, MappingSession& session, Strategy& strategy,
                       const ExplorationOptions& options,
                       const std::function<void(const DecisionRecord&)>& on_decision) {
  options.Validate();
  if (options.smoother_belief && session.LiveSmoother() == nullptr) {
    throw std::invalid_argument(
        "Explore: deciding on the smoother needs the session's live smoother");
  }
  ExplorationRun run;
  ExplorationState state;
  Arrive(robot, session, &state, &run);
  if (!state.new_camera) {
    throw std::runtime_error(
        "exploration: no camera could be mapped where the robot starts (node " +
        std::to_string(state.node) + ")" +
        (run.warnings.empty() ? "" : ": " + run.warnings.front()));
  }
  state.origin_node = state.node;
  run.origin_node = state.node;
  state.new_camera.reset();  // the origin is not a new camera to return from
  const int network_size = robot.NetworkSize();
  while (state.decisions < options.max_decisions) {
    // Every camera of the network found (mapped, or refused with its reason): done.
    if (network_size > 0 && static_cast<int>(session.Cameras().size()) >= network_size) break;
    if (robot.DistanceDriven() >= options.max_distance_m) {
      run.stopped_by_limit = true;
      break;
    }
    DecisionRecord record;
    record.index = state.decisions;
    record.node = state.node;
    if (options.smoother_belief && strategy.NeedsBelief()) {
      const auto start = std::chrono::steady_clock::now();
      session.RequestSolve();
      record.resolve_s = SecondsSince(start);
    }
    state.distance_m = robot.DistanceDriven();
    const auto start = std::chrono::steady_clock::now();
    const std::optional<Plan> plan = strategy.Next(state, session.Belief(options.smoother_belief));
    record.planner_s = SecondsSince(start);
    if (!plan) break;
    record.reason = plan->reason;
    record.edges = static_cast<int>(plan->route.edges.size());
    record.route_m = plan->route.length_m;
    state.new_camera.reset();
    for (int edge : plan->route.edges) {
      const int from = state.node;
      robot.Drive(edge, session);
      Arrive(robot, session, &state, &run);
      state.graph.Drove(edge, from, state.node);
    }
    ++state.decisions;
    record.cameras_mapped = static_cast<int>(state.camera_node.size());
    record.distance_m = robot.DistanceDriven();
    run.decisions.push_back(record);
    if (on_decision) on_decision(record);
  }
  if (state.decisions >= options.max_decisions) run.stopped_by_limit = true;
  return run;
}

}  // namespace camnet
