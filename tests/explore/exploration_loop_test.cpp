// The closed loop on a small simulated world (a random Delaunay graph of 8 camera nodes): every
// strategy finds and maps every camera; Depth-first drives least and Return-to-Origin most;
// relocalizing shrinks the map's uncertainty; the same seed gives the same bytes; and the
// office route and the project's floor plan can be explored too.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "camnet/experiment/exploration_run.h"
#include "camnet/sim/scenario.h"
#include "test_support.h"

namespace camnet {
namespace {

const ExplorationWorld& SmallGraph() {
  static const ExplorationWorld world = MakeExplorationWorld(LoadScenarioFromString(
      "name: graph8\nseed: 1\ntarget: config/target_paper.yaml\n"
      "world: {type: random_graph, graph: delaunay, nodes: 8, extent: [24, 24], min_spacing: 6, "
      "seed: 3}\n",
      "graph8.yaml", testing::SourceDir()));
  return world;
}

const ExploreOutcome& Outcome(const std::string& strategy) {
  static std::map<std::string, ExploreOutcome> cache;
  auto it = cache.find(strategy);
  if (it == cache.end()) {
    ExploreOptions options;
    options.strategy = strategy;
    it = cache.emplace(strategy, RunExploration(SmallGraph(), options, 1)).first;
  }
  return it->second;
}

TEST(ExplorationLoop, EveryStrategyMapsEveryCamera) {
  for (const std::string& name : HeuristicStrategyNames()) {
    const ExploreOutcome& o = Outcome(name);
    EXPECT_EQ(static_cast<int>(o.cameras.size()), o.cameras_total) << name;
    EXPECT_TRUE(o.run.warnings.empty()) << name << ": " << o.run.warnings.front();
    EXPECT_EQ(o.run.origin_node, 0);
    EXPECT_FALSE(o.run.stopped_by_limit);
    // Each camera was found at its own node (camera i watches node i).
    for (const CameraOutcome& c : o.cameras) EXPECT_EQ(c.node, c.cam) << name;
    EXPECT_GT(o.distance_m, 0.0);
  }
}

TEST(ExplorationLoop, DistanceAndUncertaintyOrderAsThePapersTable) {
  const ExploreOutcome& depth = Outcome("depth");
  const ExploreOutcome& nearest = Outcome("nearest");
  const ExploreOutcome& origin = Outcome("origin");
  EXPECT_LT(depth.distance_m, nearest.distance_m);
  EXPECT_LT(nearest.distance_m, origin.distance_m);
  // Going back to a mapped camera after each new one bounds the map's uncertainty.
  EXPECT_GT(depth.camera_sigma3_area_m2_mean, nearest.camera_sigma3_area_m2_mean);
  EXPECT_GT(depth.camera_sigma3_area_m2_mean, origin.camera_sigma3_area_m2_mean);
}

// Without a building map the robot learns where an edge leads by driving it: it drives edges
// that close loops to places it knows, so it drives at least as far to find every camera.
TEST(ExplorationLoop, WithoutABuildingMapEdgesAreLearnedByDriving) {
  ExploreOptions options;
  options.strategy = "depth";
  options.building_map = false;
  const ExploreOutcome o = RunExploration(SmallGraph(), options, 1);
  EXPECT_EQ(o.knowledge, "edges");
  EXPECT_EQ(Outcome("depth").knowledge, "map");
  EXPECT_EQ(static_cast<int>(o.cameras.size()), o.cameras_total);
  EXPECT_GE(o.distance_m, Outcome("depth").distance_m);
}

// The adaptive strategy decides on the belief: it maps every camera, and what it forecast for
// each plan is what driving the plan gave (traces of the cameras' position covariance).
TEST(ExplorationLoop, AdaptiveMapsEveryCameraAndItsForecastsHoldUp) {
  const ExploreOutcome& o = Outcome("adaptive");
  EXPECT_EQ(static_cast<int>(o.cameras.size()), o.cameras_total);
  EXPECT_FALSE(o.run.stopped_by_limit);
  EXPECT_GE(o.forecast.forecasts, 5);
  EXPECT_NEAR(o.forecast.map_ratio, 1.0, 0.2);
  EXPECT_NEAR(o.forecast.new_camera_ratio, 1.0, 0.3);
  // What a decision turns on: the robot where the plan ends (the whole map's trace barely
  // moves on an exploring plan, so its ratio alone says little).
  EXPECT_NEAR(o.forecast.robot_ratio, 1.0, 0.3);
  for (const DecisionRecord& d : o.run.decisions) {
    EXPECT_TRUE(std::isfinite(d.predicted_map_trace)) << d.reason;
  }
}

// On a graph this small distance is cheap against what a return gives: with a small lambda the
// adaptive strategy relocalizes and maps tighter than Depth-first, which never does (at the
// default lambda, tuned on 30-node graphs, it does not here: docs/exploration.md).
TEST(ExplorationLoop, AdaptiveWithASmallLambdaMapsTighterThanDepthFirst) {
  const ExploreOutcome& o = Outcome("adaptive@0.15");
  EXPECT_EQ(static_cast<int>(o.cameras.size()), o.cameras_total);
  EXPECT_LT(o.camera_sigma3_area_m2_mean, Outcome("depth").camera_sigma3_area_m2_mean);
}

// The forecasts are judged on the decisions of three runs pooled: one run of this small graph
// has about ten, and its median moves by tenths with the path (a clang build's rounding takes
// a different path on seed 1 and its median robot ratio alone is 1.32).
TEST(ExplorationLoop, AdaptiveDecidesOnTheLiveSmootherToo) {
  ExploreOptions options;
  options.strategy = "adaptive";
  options.backend = Backend::kSmoother;
  std::vector<DecisionRecord> decisions;
  for (int seed = 1; seed <= 3; ++seed) {
    const ExploreOutcome o = RunExploration(SmallGraph(), options, seed);
    EXPECT_EQ(static_cast<int>(o.cameras.size()), o.cameras_total) << "seed " << seed;
    EXPECT_TRUE(o.results.smoother.has_value()) << "seed " << seed;
    int resolved = 0;
    for (const DecisionRecord& d : o.run.decisions) resolved += d.resolve_s > 0.0;
    EXPECT_EQ(resolved, static_cast<int>(o.run.decisions.size())) << "seed " << seed;
    decisions.insert(decisions.end(), o.run.decisions.begin(), o.run.decisions.end());
  }
  const ForecastSummary pooled = SummarizeForecasts(decisions);
  EXPECT_GE(pooled.forecasts, 15);
  EXPECT_NEAR(pooled.map_ratio, 1.0, 0.3);
  EXPECT_NEAR(pooled.robot_ratio, 1.0, 0.3);
  std::printf("pooled over %d forecasts: map %.3f, robot %.3f, new camera %.3f\n", pooled.forecasts,
              pooled.map_ratio, pooled.robot_ratio, pooled.new_camera_ratio);
}

// Each decision counts the EKF's detections while its plan was driven, taken and gated out.
// With a gate nothing passes (chi2 <= 1e-9), every detection is gated out: no plan takes one,
// every forecast plan is counted as gated, and no median is left over plans without gating.
// With the default gate the counts add up to no more than the run's innovations, and a plan's
// realized / predicted ratios over ungated plans are a subset of the run's.
TEST(ExplorationLoop, EachDecisionCountsTheFiltersTakenAndGatedDetections) {
  ExploreOptions options;
  options.strategy = "adaptive";
  options.config.ekf.gate_chi2 = 1e-9;
  const ExploreOutcome shut = RunExploration(SmallGraph(), options, 1);
  ASSERT_GE(shut.forecast.forecasts, 5);
  int gated = 0;
  for (const DecisionRecord& d : shut.run.decisions) {
    EXPECT_EQ(d.detections_accepted, 0) << d.reason;
    EXPECT_GT(d.detections_gated, 0) << d.reason;
    gated += d.detections_gated;
  }
  EXPECT_LE(gated, static_cast<int>(shut.results.ekf.results.innovations.size()));
  EXPECT_EQ(shut.forecast.gated_plans, shut.forecast.forecasts);
  EXPECT_TRUE(std::isnan(shut.forecast.robot_ratio_ungated));
  EXPECT_TRUE(std::isnan(shut.forecast.new_camera_ratio_ungated));

  const ExploreOutcome& o = Outcome("adaptive");
  int taken = 0, out = 0, accepted_total = 0;
  for (const DecisionRecord& d : o.run.decisions) {
    taken += d.detections_accepted;
    out += d.detections_gated;
  }
  for (const InnovationRecord& r : o.results.ekf.results.innovations) accepted_total += r.accepted;
  EXPECT_GT(taken, 0);
  EXPECT_LE(taken, accepted_total);
  EXPECT_LE(taken + out, static_cast<int>(o.results.ekf.results.innovations.size()));
  EXPECT_LT(o.forecast.gated_plans, o.forecast.forecasts);
  EXPECT_TRUE(std::isfinite(o.forecast.robot_ratio_ungated));
}

// The medians over plans without a gated detection leave the gated plans out, nothing else.
TEST(ExplorationLoop, ForecastSummarySplitsPlansByGating) {
  auto plan = [](double predicted, double realized, int gated) {
    DecisionRecord d;
    d.map_trace_before = d.predicted_map_trace = d.realized_map_trace = 1.0;
    d.predicted_robot_trace = d.predicted_new_trace = predicted;
    d.realized_robot_trace = d.realized_new_trace = realized;
    d.detections_gated = gated;
    return d;
  };
  const std::vector<DecisionRecord> decisions = {plan(1.0, 1.0, 0), plan(1.0, 1.2, 0),
                                                 plan(1.0, 9.0, 3), plan(2.0, 40.0, 1),
                                                 plan(1.0, 1.1, 0)};
  const ForecastSummary s = SummarizeForecasts(decisions);
  EXPECT_EQ(s.forecasts, 5);
  EXPECT_EQ(s.gated_plans, 2);
  EXPECT_DOUBLE_EQ(s.robot_ratio, 1.2);  // of 1, 1.2, 9, 20, 1.1
  EXPECT_DOUBLE_EQ(s.robot_ratio_ungated, 1.1);
  EXPECT_DOUBLE_EQ(s.new_camera_ratio_ungated, 1.1);
}

TEST(ExplorationLoop, DepthFirstNeverReturnsOnPurpose) {
  for (const DecisionRecord& d : Outcome("depth").run.decisions) {
    EXPECT_EQ(d.reason.find("relocalize"), std::string::npos) << d.reason;
  }
  int returns = 0;
  for (const DecisionRecord& d : Outcome("origin").run.decisions) {
    returns += d.reason.find("relocalize at node 0") != std::string::npos;
  }
  EXPECT_GE(returns, 5);  // after most new cameras
}

// Seen only at its stops (or only where its plans end), the robot drives the same way (the
// paper's strategies read no belief), every detection of a passed camera is dropped and
// counted, the origin still sees every return, and the map that relied on sightings in transit
// loosens.
TEST(ExplorationLoop, SightingsOnlyAtAPlansStops) {
  std::map<std::string, ExploreOutcome> stops;
  for (const std::string name : {"depth", "origin"}) {
    ExploreOptions options;
    options.strategy = name;
    options.loop.sightings = Sightings::kStops;
    stops.emplace(name, RunExploration(SmallGraph(), options, 1));
  }
  const auto count = [](const ExploreOutcome& o, std::optional<int> cam = std::nullopt) {
    int n = 0;
    for (const ImageObservation& d : *o.results.run.detections) n += !cam || d.cam == *cam;
    return n;
  };
  for (const auto& [name, o] : stops) {
    const ExploreOutcome& all = Outcome(name);
    EXPECT_EQ(o.sightings, "stops");
    EXPECT_EQ(all.sightings, "all");
    EXPECT_EQ(all.muted_detections, 0);
    EXPECT_EQ(static_cast<int>(o.cameras.size()), o.cameras_total) << name;
    ASSERT_EQ(o.run.decisions.size(), all.run.decisions.size()) << name;
    for (std::size_t k = 0; k < o.run.decisions.size(); ++k) {
      EXPECT_EQ(o.run.decisions[k].reason, all.run.decisions[k].reason) << name;
    }
    EXPECT_EQ(o.distance_m, all.distance_m) << name;
    // The simulator's images are the same; the session drops the passed cameras' share.
    EXPECT_GT(o.muted_detections, 0) << name;
    EXPECT_EQ(count(o) + o.muted_detections, count(all)) << name;
  }
  // Return-to-Origin's returns stop at the origin: its camera still sees each, Depth-first's
  // passes are muted. A predicting strategy is refused (its forecast counts every camera).
  EXPECT_GT(count(stops.at("origin"), 0), count(stops.at("depth"), 0));
  EXPECT_GT(stops.at("origin").camera_sigma3_area_m2_mean,
            Outcome("origin").camera_sigma3_area_m2_mean);
  // Seen only where its plans end, the same run loses the stops' sightings too: a superset
  // muted, and a looser map still.
  ExploreOptions ends;
  ends.strategy = "origin";
  ends.loop.sightings = Sightings::kEnds;
  const ExploreOutcome at_ends = RunExploration(SmallGraph(), ends, 1);
  EXPECT_EQ(at_ends.sightings, "ends");
  EXPECT_EQ(at_ends.distance_m, Outcome("origin").distance_m);
  EXPECT_GT(at_ends.muted_detections, stops.at("origin").muted_detections);
  EXPECT_EQ(count(at_ends) + at_ends.muted_detections, count(Outcome("origin")));
  EXPECT_GT(at_ends.camera_sigma3_area_m2_mean, stops.at("origin").camera_sigma3_area_m2_mean);
  EXPECT_EQ(ParseSightings("stops"), Sightings::kStops);
  EXPECT_THROW(ParseSightings("some"), std::invalid_argument);
  ExploreOptions adaptive;
  adaptive.strategy = "adaptive";
  adaptive.loop.sightings = Sightings::kEnds;
  EXPECT_THROW(RunExploration(SmallGraph(), adaptive, 1), std::invalid_argument);
}

TEST(ExplorationLoop, TheSameSeedGivesTheSameBytes) {
  ExploreOptions options;
  options.strategy = "nearest";
  const ExploreOutcome again = RunExploration(SmallGraph(), options, 1);
  EXPECT_EQ(ExploreJson(again, false), ExploreJson(Outcome("nearest"), false));
  const ExploreOutcome other = RunExploration(SmallGraph(), options, 2);
  EXPECT_NE(ExploreJson(other, false), ExploreJson(Outcome("nearest"), false));
}

TEST(ExplorationLoop, TheOfficeRouteIsACycleOfItsCameras) {
  const ExplorationWorld world =
      MakeExplorationWorld(LoadScenario(testing::SourceDir() / "config" / "office.yaml"));
  ASSERT_GE(world.graph.nodes.size(), 2u);
  EXPECT_EQ(world.graph.edges.size(), world.graph.nodes.size());  // a cycle
  int cameras = 0;
  for (const auto& [node, cams] : world.cameras_at_node) cameras += static_cast<int>(cams.size());
  EXPECT_EQ(cameras, static_cast<int>(world.scenario.cameras.size()));
  // The edges follow the route: consecutive points are at most a step apart.
  for (const GraphEdge& e : world.graph.edges) {
    for (std::size_t k = 1; k < e.path.size(); ++k) {
      EXPECT_LE((e.path[k] - e.path[k - 1]).norm(),
                world.scenario.options.motion.step_length_m + 1e-9);
    }
  }
}

}  // namespace
}  // namespace camnet
