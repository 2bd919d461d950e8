#pragma once
// The closed loop of exploration (docs/exploration.md): the strategy decides, the robot drives
// (and calibrates each new camera it finds with the configured manoeuvre), the mapping session
// calibrates, maps and updates the estimator, the strategy decides again. The robot starts in
// view of its first camera, which fixes the map's frame.

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "camnet/explore/exploration_robot.h"
#include "camnet/explore/strategy.h"
#include "camnet/pipeline/mapping_session.h"

namespace camnet {

// Which cameras see the robot (docs/exploration.md). kAll: every camera whose view it crosses,
// the mapped cameras it passes on the way too. kStops: only at the places a plan names, the
// place it heads for (Route::to: a return's camera, the frontier it explores from) and where
// it ends (a camera found there). kEnds: only where a plan ends. The mapped cameras of the
// other places it passes are muted (MappingSession::MuteCameras). The paper does not say which
// its robot had. kStops and kEnds are for the paper's strategies: a predicting strategy's
// forecast counts every camera passed (RunExploration refuses the pair).
enum class Sightings { kAll, kStops, kEnds };
const char* SightingsName(Sightings s);  // "all", "stops", "ends"
// std::invalid_argument naming the known values otherwise.
Sightings ParseSightings(const std::string& name);

struct ExplorationOptions {
  // Decide on the live smoother's belief (the session must keep one; it is re-solved before
  // each decision of a strategy that reads covariances) instead of the EKF's.
  bool smoother_belief = false;
  int max_decisions = 100000;     // >= 1
  double max_distance_m = 1.0e7;  // > 0: stop once the robot has driven this far
  Sightings sightings = Sightings::kAll;
  void Validate() const;  // std::invalid_argument naming the field
};

struct DecisionRecord {
  int index = 0;
  int node = 0;            // where it was taken
  std::string reason;      // the plan's
  int edges = 0;           // in its route
  double route_m = 0.0;    // the route's length
  double planner_s = 0.0;  // time the strategy took to decide (smoother re-solve excluded)
  double resolve_s = 0.0;  // time the belief's refresh took (0 when none)
  int cameras_mapped = 0;  // after driving it
  double distance_m = 0.0;
  // The EKF's detections while the plan was driven: taken into the estimate, and gated out
  // (their innovation failed the filter's chi-square gate, EkfOptions::gate_chi2). A forecast
  // counts every sighting as taken.
  int detections_accepted = 0;
  int detections_gated = 0;
  // A predicting strategy's forecast against the belief after driving the plan (read at the
  // next decision, after the smoother's re-solve): position traces (m^2) of the cameras mapped
  // when it was chosen (and that trace at the decision), of the camera it expected to find,
  // and of the robot's x-y; NaN when not predicted or not found.
  double map_trace_before = std::numeric_limits<double>::quiet_NaN();
  double predicted_map_trace = std::numeric_limits<double>::quiet_NaN();
  double realized_map_trace = std::numeric_limits<double>::quiet_NaN();
  double predicted_new_trace = std::numeric_limits<double>::quiet_NaN();
  double realized_new_trace = std::numeric_limits<double>::quiet_NaN();
  double predicted_robot_trace = std::numeric_limits<double>::quiet_NaN();
  double realized_robot_trace = std::numeric_limits<double>::quiet_NaN();
};

struct ExplorationRun {
  std::vector<DecisionRecord> decisions;
  int origin_node = 0;
  std::map<int, int> camera_node;     // mapped camera -> node it was found at
  std::vector<std::string> warnings;  // cameras that could not be calibrated or mapped
  bool stopped_by_limit = false;
  std::string verdict;  // Strategy::Verdict at the end
};

// Runs the loop to the end (every camera of the network found, or the strategy has no plan
// left) or a limit. `on_decision` (optional)
// is called after each decision is driven. Throws std::runtime_error when no camera can be
// mapped where the robot starts, and what the robot and the session throw.
ExplorationRun Explore(ExplorationRobot& robot, MappingSession& session, Strategy& strategy,
                       const ExplorationOptions& options,
                       const std::function<void(const DecisionRecord&)>& on_decision = {});

}  // namespace camnet
