#include "camnet/explore/exploration_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

#include "camnet/explore/belief_snapshot.h"
#include "camnet/geometry/pose3.h"

namespace camnet {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::set<int> MappedCameras(const MappingSession& session) {
  const std::vector<int> cams = session.Filter().Cameras();
  return std::set<int>(cams.begin(), cams.end());
}

// Where the place is by the online filter's estimate (the EKF always runs; the live smoother
// is only re-solved at decisions): the robot's pose, and the robot seen from the place's camera.
void NotePlace(const MappingSession& session, ExplorationState* state) {
  const Estimator& filter = session.Filter();
  const Pose2 robot = filter.RobotPose();
  state->node_pose[state->node] = robot;
  for (const auto& [cam, node] : state->camera_node) {
    if (node != state->node || !filter.HasCamera(cam)) continue;
    state->node_in_camera[node] = Compose(Inverse(filter.CameraPose(cam)), Lift(robot));
  }
}

void NoteCalibration(const MappingSession& session, int cam, ExplorationState* state) {
  if (const CalibrationResult* c = session.Calibration(cam)) {
    state->intrinsics[cam] = KnownIntrinsics{c->camera, c->intrinsics_covariance};
  }
}

double PositionTrace(const BeliefSnapshot& b, int i) {
  const int r = BeliefSnapshot::Row(i);
  return b.covariance.block<3, 3>(r, r).trace();
}

// The forecast of the previous decision against the belief now.
void ScoreForecast(const PlanForecast& forecast, const Estimator& belief,
                   const std::optional<int>& found, DecisionRecord* record) {
  record->map_trace_before = forecast.map_position_trace_before;
  record->predicted_map_trace = forecast.map_position_trace;
  record->predicted_robot_trace = forecast.robot_position_trace;
  const BeliefSnapshot now = BeliefSnapshot::Of(belief, forecast.cams);
  record->realized_robot_trace = now.covariance.topLeftCorner<2, 2>().trace();
  double trace = 0.0;
  for (int i = 0; i < now.NumCameras(); ++i) trace += PositionTrace(now, i);
  record->realized_map_trace = trace;
  if (std::isfinite(forecast.new_camera_position_trace) && found && belief.HasCamera(*found)) {
    record->predicted_new_trace = forecast.new_camera_position_trace;
    record->realized_new_trace = belief.CameraCovariance(*found).topLeftCorner<3, 3>().trace();
  }
}

// First arrival at a node: learn its edges, calibrate the camera that watches it (if any), and
// note the cameras the session has mapped since.
void Arrive(ExplorationRobot& robot, MappingSession& session, ExplorationState* state,
            ExplorationRun* run) {
  const int node = robot.Node();
  state->node = node;
  if (state->graph.Visited(node)) {
    NotePlace(session, state);
    return;
  }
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
    NoteCalibration(session, cam, state);
  }
  NotePlace(session, state);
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

// The mapped cameras that may not see the robot on `route`: none with kAll; else every one but
// those of its last place when that is known (a route ending on an unexplored edge ends at a
// new place, with no mapped camera) and, with kStops, of the place it heads for (route.to).
std::set<int> CamerasPassed(const ExplorationState& state, const Route& route,
                            Sightings sightings) {
  if (sightings == Sightings::kAll) return {};
  std::optional<int> end = state.node;
  for (int edge : route.edges) {
    end = state.graph.Explored(edge) ? std::optional<int>(state.graph.OtherEnd(edge, *end))
                                     : std::nullopt;
    if (!end) break;
  }
  std::set<int> passed;
  for (const auto& [cam, node] : state.camera_node) {
    const bool stop = (end && node == *end) || (sightings == Sightings::kStops && node == route.to);
    if (!stop) passed.insert(cam);
  }
  return passed;
}

}  // namespace

const char* SightingsName(Sightings s) {
  switch (s) {
    case Sightings::kAll:
      return "all";
    case Sightings::kStops:
      return "stops";
    case Sightings::kEnds:
      return "ends";
  }
  return "all";
}

Sightings ParseSightings(const std::string& name) {
  for (Sightings s : {Sightings::kAll, Sightings::kStops, Sightings::kEnds}) {
    if (name == SightingsName(s)) return s;
  }
  throw std::invalid_argument("unknown sightings '" + name + "' (known: all, stops, ends)");
}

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
  state.network_size = network_size;
  std::optional<PlanForecast> forecast;  // of the plan driven last
  std::optional<int> found;              // the camera that plan found
  while (state.decisions < options.max_decisions) {
    // Every camera of the network found (mapped, or refused with its reason): done, unless the
    // strategy goes on (it then ends by returning no plan).
    if (network_size > 0 && static_cast<int>(session.Cameras().size()) >= network_size &&
        strategy.StopsWhenAllFound()) {
      break;
    }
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
    if (forecast && !run.decisions.empty()) {
      ScoreForecast(*forecast, session.Belief(options.smoother_belief), found,
                    &run.decisions.back());
    }
    state.distance_m = robot.DistanceDriven();
    const auto start = std::chrono::steady_clock::now();
    const std::optional<Plan> plan = strategy.Next(state, session.Belief(options.smoother_belief));
    record.planner_s = SecondsSince(start);
    if (!plan) break;
    record.reason = plan->reason;
    record.edges = static_cast<int>(plan->route.edges.size());
    record.route_m = plan->route.length_m;
    forecast = plan->forecast;
    found.reset();
    state.new_camera.reset();
    const std::set<int> muted = CamerasPassed(state, plan->route, options.sightings);
    const int accepted_before = session.FilterStats().num_accepted;
    const int gated_before = session.FilterStats().num_rejected;
    for (int edge : plan->route.edges) {
      const int from = state.node;
      session.MuteCameras(muted);
      robot.Drive(edge, session);
      session.MuteCameras({});  // the manoeuvre at a new place is seen
      Arrive(robot, session, &state, &run);
      state.graph.Drove(edge, from, state.node);
      if (state.new_camera) found = state.new_camera;
    }
    ++state.decisions;
    record.detections_accepted = session.FilterStats().num_accepted - accepted_before;
    record.detections_gated = session.FilterStats().num_rejected - gated_before;
    record.cameras_mapped = static_cast<int>(state.camera_node.size());
    record.distance_m = robot.DistanceDriven();
    run.decisions.push_back(record);
    if (on_decision) on_decision(record);
  }
  if (state.decisions >= options.max_decisions) run.stopped_by_limit = true;
  // The last plan's forecast, against the belief at the end.
  if (forecast && !run.decisions.empty()) {
    if (options.smoother_belief) session.RequestSolve();
    ScoreForecast(*forecast, session.Belief(options.smoother_belief), found, &run.decisions.back());
  }
  run.verdict = strategy.Verdict();
  return run;
}

}  // namespace camnet
