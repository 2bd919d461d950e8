// The adaptive strategy weighs the information a plan is forecast to give the map against its
// distance: on a corridor where the robot has drifted far from its last camera, a small lambda
// sends it back to that camera before exploring on, a large one explores at once, and the cap
// on the robot's uncertainty forces the return whatever lambda is. The bound mode revisits
// until its bound holds, or says it cannot be reached.

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/explore/adaptive_strategy.h"
#include "camnet/explore/candidate_plans.h"
#include "camnet/geometry/pose3.h"
#include "camnet/target/target_config.h"
#include "camnet/world/world_camera.h"
#include "test_support.h"

namespace camnet {
namespace {

std::shared_ptr<const TargetModel> Target() {
  static const auto target = std::make_shared<const TargetModel>(
      LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml"));
  return target;
}

Pose3 CameraOver(double x) { return LookAtPose(Vec3(x + 1.5, 0.0, 2.1), Vec3(x, 0.0, 0.5)); }

// A corridor 0 -(e0)- 1 -(e1)- 2 -(e2, unexplored)- 3, 10 m edges along x. Cameras 10 and 11
// hang over nodes 0 and 1 and are mapped; the robot stands at node 2 after a drift of
// `drift_sigma_m` (1 sigma, each axis) since node 1.
struct Corridor {
  Ekf ekf{Pose2{}, Mat3::Zero(), 0};
  ExplorationState state;
};

// Camera cam over x = cam_x sees the robot at its true pose `robot` (noise-free).
void Measure(Ekf* ekf, int cam, double cam_x, const Pose2& robot, bool add) {
  const Pose3 z = PredictVisitMeasurement(robot, CameraOver(cam_x));
  const std::optional<VisitNoise> noise =
      PredictVisitNoise(DefaultWebcam(), std::nullopt, *Target(), z, 0.3);
  ASSERT_TRUE(noise.has_value());
  Observation o;
  o.measurement.cam = cam;
  o.measurement.t_ns = ekf->TimeNs();
  o.measurement.T_cam_robot = z;
  o.measurement.covariance = noise->per_image;
  if (add) {
    ekf->AddCamera(o, nullptr);
  } else {
    ekf->Observe(o);
  }
}

std::unique_ptr<Corridor> MakeCorridor(double drift_sigma_m) {
  auto c = std::make_unique<Corridor>();
  Measure(&c->ekf, 10, 0.0, Pose2{}, true);
  const Mat3 step = Vec3(1e-3, 1e-3, 1e-5).asDiagonal();
  for (int k = 1; k <= 10; ++k) c->ekf.Propagate(k * 1000000000LL, Pose2{1.0, 0.0, 0.0}, step);
  Measure(&c->ekf, 11, 10.0, Pose2{10.0, 0.0, 0.0}, true);
  const Mat3 drift =
      Vec3(drift_sigma_m * drift_sigma_m / 10.0, drift_sigma_m * drift_sigma_m / 10.0, 1e-5)
          .asDiagonal();
  for (int k = 11; k <= 20; ++k) c->ekf.Propagate(k * 1000000000LL, Pose2{1.0, 0.0, 0.0}, drift);
  ExplorationState& s = c->state;
  s.graph.Visit(0, {{0, 10.0, 1}});
  s.graph.Visit(1, {{0, 10.0, 0}, {1, 10.0, 2}});
  s.graph.Drove(0, 0, 1);
  s.graph.Visit(2, {{1, 10.0, 1}, {2, 10.0, 3}});
  s.graph.Drove(1, 1, 2);
  s.node = 2;
  s.origin_node = 0;
  s.camera_node = {{10, 0}, {11, 1}};
  s.network_size = 4;
  s.node_pose = {{0, Pose2{}}, {1, Pose2{10.0, 0.0, 0.0}}, {2, c->ekf.RobotPose()}};
  for (const auto& [cam, node] : s.camera_node) {
    const Pose2 at = s.node_pose[node];
    s.node_in_camera[node] = PredictVisitMeasurement(at, CameraOver(at.x));
    s.intrinsics[cam].camera = DefaultWebcam();
  }
  return c;
}

// Drives `route` along the corridor as the forecast assumes: turn to face the next node, 10 m
// in 1 m steps, then ten images from the camera over it (if any).
void Drive(Ekf* ekf, ExplorationState* state, const Route& route, Pose2* truth) {
  const Mat3 step = Vec3(1e-3, 1e-3, 1e-5).asDiagonal();
  int node = route.from;
  for (int edge : route.edges) {
    const int next = state->graph.OtherEnd(edge, node);
    const double heading = next > node ? 0.0 : 3.141592653589793;
    std::int64_t t = ekf->TimeNs();
    ekf->Propagate(t += 1000000000LL, Pose2{0.0, 0.0, WrapAngle(heading - truth->theta)}, step);
    for (int k = 0; k < 10; ++k) ekf->Propagate(t += 1000000000LL, Pose2{1.0, 0.0, 0.0}, step);
    *truth = Pose2{10.0 * next, 0.0, heading};
    if (next <= 1) {
      for (int k = 0; k < 10; ++k) Measure(ekf, 10 + next, 10.0 * next, *truth, false);
    }
    node = next;
  }
  state->node = node;
}

std::optional<Plan> Decide(const Corridor& c, AdaptiveOptions options) {
  return MakeAdaptiveStrategy(Target(), options)->Next(c.state, c.ekf);
}

TEST(AdaptiveStrategy, ReturnsToTheLastCameraWhenDistanceIsCheap) {
  const auto c = MakeCorridor(1.0);
  AdaptiveOptions cheap;
  cheap.lambda_start = cheap.lambda_end = 0.01;
  const std::optional<Plan> back = Decide(*c, cheap);
  ASSERT_TRUE(back.has_value());
  // Back along e1 to camera 11 (and possibly on to camera 10) first, then out along e2.
  ASSERT_GE(back->route.edges.size(), 3u) << back->reason;
  EXPECT_EQ(back->route.edges.front(), 1) << back->reason;
  EXPECT_EQ(back->route.edges.back(), 2) << back->reason;
  ASSERT_TRUE(back->forecast.has_value());
  EXPECT_EQ(back->forecast->cams, (std::vector<int>{10, 11}));

  AdaptiveOptions dear;
  dear.lambda_start = dear.lambda_end = 100.0;
  const std::optional<Plan> on = Decide(*c, dear);
  ASSERT_TRUE(on.has_value());
  EXPECT_EQ(on->route.edges, (std::vector<int>{2})) << on->reason;
}

TEST(AdaptiveStrategy, TheForecastNewCameraIsBetterAfterTheReturn) {
  const auto c = MakeCorridor(1.0);
  AdaptiveOptions options;
  CandidatePlanner planner(Target(), options);
  const BeliefSnapshot now = BeliefSnapshot::Of(c->ekf);
  double direct = -1, via = -1;
  for (const CandidatePlan& p : planner.ExplorationCandidates(c->state, now)) {
    const BeliefSnapshot after = planner.Forecast(c->state, now, p);
    ASSERT_EQ(after.NumCameras(), 3);
    EXPECT_EQ(after.cams.back(), -1);
    const double area = after.covariance.block<2, 2>(15, 15).determinant();
    if (p.route.edges == std::vector<int>{2}) direct = area;
    if (p.route.edges == std::vector<int>{1, 1, 2}) via = area;
  }
  ASSERT_GT(direct, 0.0);
  ASSERT_GT(via, 0.0);
  // The return removes the 1 m drift; what is left is the 20 m from camera 11 to node 3 at the
  // default odometry noise (about 1 deg of heading per metre).
  EXPECT_LT(via, 0.5 * direct);
}

// Each criterion, computed here by hand from the forecasts' camera position blocks: d the log
// det of their joint covariance, a its trace, area the sum of the 3-sigma x-y ellipse areas
// (what the studies score), m the sum of each camera's own log det. The strategy's choice is
// the candidate minimizing it plus lambda times the distance, for lambdas on both sides of the
// switch from returning to exploring at once; in relative units lambda is multiplied by
// sqrt(network size) / (mean known edge length).
double ByHand(const BeliefSnapshot& b, InformationCriterion criterion) {
  const int n = b.NumCameras();
  Eigen::MatrixXd W(3 * n, 3 * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      W.block<3, 3>(3 * i, 3 * j) =
          b.covariance.block<3, 3>(BeliefSnapshot::Row(i), BeliefSnapshot::Row(j));
    }
  }
  double sum = 0.0;
  switch (criterion) {
    case InformationCriterion::kLogDet:
      return std::log(W.determinant());
    case InformationCriterion::kTrace:
      return W.trace();
    case InformationCriterion::kArea:
      for (int i = 0; i < n; ++i) {
        sum += 9.0 * std::numbers::pi * std::sqrt(W.block<2, 2>(3 * i, 3 * i).determinant());
      }
      return sum;
    case InformationCriterion::kMarginalLogDet:
      for (int i = 0; i < n; ++i) sum += std::log(W.block<3, 3>(3 * i, 3 * i).determinant());
      return sum;
  }
  return sum;
}

TEST(AdaptiveStrategy, EachCriterionTradesItsUncertaintyAgainstDistance) {
  const auto c = MakeCorridor(1.0);
  const double relative_scale = std::sqrt(4.0) / 10.0;  // 4 places, 10 m edges
  for (InformationCriterion criterion :
       {InformationCriterion::kLogDet, InformationCriterion::kTrace, InformationCriterion::kArea,
        InformationCriterion::kMarginalLogDet}) {
    AdaptiveOptions options;
    options.criterion = criterion;
    CandidatePlanner planner(Target(), options);
    const BeliefSnapshot now = BeliefSnapshot::Of(c->ekf);
    std::vector<std::pair<std::vector<int>, std::pair<double, double>>> candidates;
    for (const CandidatePlan& p : planner.ExplorationCandidates(c->state, now)) {
      candidates.push_back(
          {p.route.edges,
           {ByHand(planner.Forecast(c->state, now, p), criterion), p.route.length_m}});
    }
    ASSERT_GE(candidates.size(), 2u);
    int returns = 0, explores = 0;
    for (bool relative : {false, true}) {
      for (double lambda = 1e-4; lambda < 1e4; lambda *= 3.0) {
        double best = std::numeric_limits<double>::infinity();
        std::vector<int> expected;
        for (const auto& [edges, cost] : candidates) {
          const double v = cost.first + (relative ? lambda * relative_scale : lambda) * cost.second;
          if (v < best) {
            best = v;
            expected = edges;
          }
        }
        options.lambda_start = options.lambda_end = lambda;
        options.lambda_relative = relative;
        const std::optional<Plan> plan = Decide(*c, options);
        ASSERT_TRUE(plan.has_value());
        const std::string name = InformationCriterionName(criterion);
        EXPECT_EQ(plan->route.edges, expected)
            << name << " lambda " << lambda << " relative " << relative;
        (expected.size() > 1 ? returns : explores) += 1;
      }
    }
    // The lambdas straddle the switch, so both choices were checked.
    EXPECT_GT(returns, 0) << InformationCriterionName(criterion);
    EXPECT_GT(explores, 0) << InformationCriterionName(criterion);
  }
}

// A mapped camera is reached from each of its known edges ("from a new direction"), capped to
// the shortest `arrivals` routes so that complete graphs do not grow the candidates as n^2.
TEST(AdaptiveStrategy, ArrivalsAreCappedToTheShortestRoutes) {
  const auto c = MakeCorridor(1.0);
  const BeliefSnapshot now = BeliefSnapshot::Of(c->ekf);
  AdaptiveOptions all;
  const CandidatePlanner every(Target(), all);
  // Node 1 (camera 11) has two known edges: from node 2 directly, or round by node 0.
  const std::vector<Route> both = every.Arrivals(c->state, 2, 1);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].edges, (std::vector<int>{1}));
  EXPECT_EQ(both[1].edges, (std::vector<int>{1, 0, 0}));
  AdaptiveOptions one;
  one.arrivals = 1;
  const CandidatePlanner capped(Target(), one);
  const std::vector<Route> shortest = capped.Arrivals(c->state, 2, 1);
  ASSERT_EQ(shortest.size(), 1u);
  EXPECT_EQ(shortest[0].edges, both[0].edges);
  EXPECT_LT(capped.ExplorationCandidates(c->state, now).size(),
            every.ExplorationCandidates(c->state, now).size());
  one.arrivals = 0;
  EXPECT_THROW(one.Validate(), std::invalid_argument);
}

TEST(AdaptiveStrategy, TheCapOnTheRobotsUncertaintyForcesTheReturn) {
  const auto c = MakeCorridor(1.0);
  AdaptiveOptions dear;
  dear.lambda_start = dear.lambda_end = 100.0;
  dear.robot_sigma_cap_m = 0.5;
  const std::optional<Plan> plan = Decide(*c, dear);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->route.edges, (std::vector<int>{1, 1, 2})) << plan->reason;
  // Within the cap nothing is forced.
  dear.robot_sigma_cap_m = 5.0;
  EXPECT_EQ(Decide(*c, dear)->route.edges, (std::vector<int>{2}));
}

TEST(AdaptiveStrategy, BoundModeRevisitsUntilTheBoundHoldsOrSaysItCannot) {
  auto c = MakeCorridor(1.0);
  c->state.network_size = 2;  // every camera found
  c->state.graph = ExplorationGraph();
  c->state.graph.Visit(0, {{0, 10.0, 1}});
  c->state.graph.Visit(1, {{0, 10.0, 0}, {1, 10.0, 2}});
  c->state.graph.Drove(0, 0, 1);
  c->state.graph.Visit(2, {{1, 10.0, 1}});
  c->state.graph.Drove(1, 1, 2);
  AdaptiveOptions loose;
  loose.bound_sigma3_m = 10.0;  // met already
  auto strategy = MakeAdaptiveStrategy(Target(), loose);
  EXPECT_FALSE(strategy->StopsWhenAllFound());
  EXPECT_FALSE(strategy->Next(c->state, c->ekf).has_value());
  EXPECT_NE(strategy->Verdict().find("bound reached"), std::string::npos) << strategy->Verdict();

  // Back at camera 11 (turn, 10 m), where every revisit is driven from.
  const Mat3 step = Vec3(1e-3, 1e-3, 1e-5).asDiagonal();
  c->ekf.Propagate(21000000000LL, Pose2{0.0, 0.0, 3.141592653589793}, step);
  for (int k = 1; k <= 10; ++k) {
    c->ekf.Propagate((21 + k) * 1000000000LL, Pose2{1.0, 0.0, 0.0}, step);
  }
  c->state.node = 1;
  const Pose2 at_camera{10.0, 0.0, 3.141592653589793};
  // With intrinsics this uncertain, their error alone (which no revisit lowers) is over the
  // bound: the verdict comes at once, before any driving.
  for (auto& [cam, k] : c->state.intrinsics) k.covariance.diagonal().head<4>() << 36, 36, 16, 16;
  AdaptiveOptions tight;
  tight.bound_sigma3_m = 1e-6;  // far below any camera's noise
  auto floored = MakeAdaptiveStrategy(Target(), tight);
  EXPECT_FALSE(floored->Next(c->state, c->ekf).has_value());
  EXPECT_NE(floored->Verdict().find("intrinsics errors alone leave 1 of 1 cameras over"),
            std::string::npos)
      << floored->Verdict();
  // Known intrinsics leave no floor: the revisits go on while they are forecast to help.
  for (auto& [cam, k] : c->state.intrinsics) k.covariance.setZero();
  auto hopeless = MakeAdaptiveStrategy(Target(), tight);
  // Revisits are forecast to help for a while; the verdict comes once none does. Each plan is
  // "driven" by the visit it forecasts (camera 11's images of the robot at its node).
  int plans = 0;
  Pose2 truth = at_camera;
  while (std::optional<Plan> p = hopeless->Next(c->state, c->ekf)) {
    ASSERT_LT(++plans, 200) << "never gave up";
    Drive(&c->ekf, &c->state, p->route, &truth);
  }
  EXPECT_GT(plans, 0);
  EXPECT_NE(hopeless->Verdict().find("bound out of reach"), std::string::npos)
      << hopeless->Verdict();
  EXPECT_EQ(hopeless->Verdict().find("alone"), std::string::npos) << hopeless->Verdict();
}

TEST(AdaptiveStrategy, SpecsAndOptionsAreChecked) {
  EXPECT_NO_THROW(CheckStrategySpec("adaptive"));
  EXPECT_NO_THROW(CheckStrategySpec("adaptive@0.05"));
  EXPECT_NO_THROW(CheckStrategySpec("bound"));
  EXPECT_THROW(CheckStrategySpec("nearest@0.1"), std::invalid_argument);
  EXPECT_THROW(CheckStrategySpec("adaptive@x"), std::invalid_argument);
  EXPECT_THROW(CheckStrategySpec("adaptive@-1"), std::invalid_argument);
  EXPECT_THROW(CheckStrategySpec("greedy"), std::invalid_argument);
  AdaptiveOptions bad;
  bad.horizon = 0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  EXPECT_EQ(MakeStrategy("bound@0.2", Target(), AdaptiveOptions{})->name(), "bound");
  EXPECT_TRUE(MakeStrategy("adaptive", Target(), AdaptiveOptions{})->NeedsBelief());
  EXPECT_EQ(ParseInformationCriterion("a"), InformationCriterion::kTrace);
  EXPECT_EQ(ParseInformationCriterion("area"), InformationCriterion::kArea);
  EXPECT_EQ(ParseInformationCriterion("m"), InformationCriterion::kMarginalLogDet);
  for (InformationCriterion c :
       {InformationCriterion::kLogDet, InformationCriterion::kTrace, InformationCriterion::kArea,
        InformationCriterion::kMarginalLogDet}) {
    EXPECT_EQ(ParseInformationCriterion(InformationCriterionName(c)), c);
  }
  EXPECT_THROW(ParseInformationCriterion("e"), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
