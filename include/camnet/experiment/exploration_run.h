#pragma once
// One exploration in simulation (`camnet explore`, docs/exploration.md): a world, a strategy, a
// back-end and a seed; the closed loop run to its end; the back-end's map scored against the
// simulator's truth.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "camnet/eval/metrics.h"
#include "camnet/eval/origin_frame.h"
#include "camnet/experiment/exploration_world.h"
#include "camnet/explore/adaptive_strategy.h"
#include "camnet/explore/exploration_loop.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_session.h"

namespace camnet {

struct ExploreOptions {
  std::string strategy = "depth";  // a spec MakeStrategy takes (camnet/explore/adaptive_strategy.h)
  // The adaptive and bound strategies' settings; the odometry model and the pixel noise are
  // the world's (the robot knows its own odometry and its cameras' corner noise).
  AdaptiveOptions adaptive;
  Backend backend = Backend::kEkf;  // whose map is scored (and, for a strategy that reads
                                    // covariances, whose belief it decides on)
  MappingConfig config;             // pipeline, EKF and smoother settings
  ExplorationOptions loop;
  // What the robot knows of the structure (docs/exploration.md): true, a building map of the
  // corridors (every edge's ends, not the cameras: the paper's setting, whose distances it
  // reproduces); false, at a node the edges leaving it, each one's far end learned by
  // driving it.
  bool building_map = true;
  // After the exploration (and the map's scoring), drive back to the origin and then a fixed
  // path of about this many metres through the world's graph (from the origin to the node
  // whose distance from it is closest), localizing with the EKF in the map just built; 0: no.
  double navigation_m = 0.0;
};

// The navigation test's result (the paper's Fig. 10a-c).
struct NavigationOutcome {
  double path_m = 0.0;  // length of the fixed path
  int goal_node = 0;
  double final_error_m = 0.0;         // |EKF position - truth| at its end
  double final_sigma3_area_m2 = 0.0;  // the robot's 3-sigma x-y ellipse there
};

// A predicting strategy's forecasts against what driving gave: the median over decisions of
// realized / predicted position trace (cameras mapped at the decision; the camera found; the
// robot at the plan's end), and of realized / predicted reduction of the map's trace (over the
// plans forecast to reduce it by 1 % or more); NaN when none.
struct ForecastSummary {
  double map_ratio = 0.0;
  double new_camera_ratio = 0.0;
  double robot_ratio = 0.0;
  double reduction_ratio = 0.0;
  int forecasts = 0;   // decisions with a forecast
  int reductions = 0;  // of them forecast to cut the map's trace by 1 % or more
  // The forecast counts every sighting as taken; the EKF gates out the ones its innovation
  // test fails. The robot's and the new camera's medians again, over the plans during which
  // the EKF gated out no detection, and how many plans it gated at least one out of.
  double robot_ratio_ungated = 0.0;
  double new_camera_ratio_ungated = 0.0;
  int gated_plans = 0;
};
ForecastSummary SummarizeForecasts(const std::vector<DecisionRecord>& decisions);
// The four medians by their JSON keys (explore.json and the study's runs), in that order.
std::vector<std::pair<const char*, double*>> ForecastRatioFields(ForecastSummary* summary);
// The two medians over plans without a gated detection, by their JSON keys (added 2026-12-25:
// a study written before has neither).
std::vector<std::pair<const char*, double*>> ForecastUngatedFields(ForecastSummary* summary);

struct CameraOutcome {
  int cam = 0;
  int node = 0;                 // where the robot found it
  double sigma3_area_m2 = 0.0;  // 3-sigma x-y ellipse of its position (box-plus tangent)
  double position_error_m = 0.0;
  Pose3 T_world_cam = Pose3::Identity();
  Mat6 covariance = Mat6::Zero();
};

struct ExploreOutcome {
  std::string world;  // the scenario's name
  std::string strategy;
  std::string backend;
  std::uint64_t seed = 0;
  std::string knowledge;     // "edges" or "map" (ExploreOptions::building_map)
  std::string sightings;     // SightingsName(ExplorationOptions::sightings)
  int muted_detections = 0;  // dropped in transit (MappingSession::MuteCameras)
  ExplorationRun run;
  SessionResults results;  // the session's Finish (the smoother's refinement for kSmoother)
  Dataset truth;           // the run with ground truth
  MapMetrics metrics;      // of the back-end's map
  // The same map in the frame of its first camera (docs/exploration.md): what the exploration
  // left, without the first camera's own yaw error that turns the whole map.
  OriginFrameMetrics origin_frame;
  std::vector<CameraOutcome> cameras;
  int cameras_total = 0;  // in the world
  double distance_m = 0.0;
  double camera_sigma3_area_m2_mean = 0.0;  // NaN with no camera mapped
  double planner_seconds_mean = 0.0;        // per decision
  double planner_seconds_max = 0.0;
  double seconds = 0.0;      // the whole run
  ForecastSummary forecast;  // a predicting strategy's forecasts against what driving gave
  std::optional<NavigationOutcome> navigation;
  // The map the back-end gave (results.ekf's or results.smoother's), and the joint covariance
  // of its cameras (empty when it could not be computed).
  const MappingResults& MapResults() const;
  const Eigen::MatrixXd& MapJointCovariance() const;
};

// The map's metrics in the frame of its first mapped camera (the earliest t_added_ns); NaN
// when the map is empty or `joint` does not match it.
OriginFrameMetrics OriginFrameOf(const GroundTruth& truth, const MapEstimate& map,
                                 const Eigen::MatrixXd& joint);

// Throws what the loop and the session throw; std::invalid_argument for an unknown strategy.
ExploreOutcome RunExploration(const ExplorationWorld& world, const ExploreOptions& options,
                              std::uint64_t seed,
                              const std::function<void(const DecisionRecord&)>& on_decision = {});

// explore.json: the run's numbers, every camera, every decision (keys in docs/exploration.md).
// Without the timing fields (with_timing false) the same seed gives the same bytes.
std::string ExploreJson(const ExploreOutcome& outcome, bool with_timing = true);

}  // namespace camnet
