// The adaptive strategy weighs the information a plan is forecast to give the map against its
// distance: on a corridor where the robot has drifted far from its last camera, a small lambda
// sends it back to that camera before exploring on, a large one explores at once, and the cap
// on the robot's uncertainty forces the return whatever lambda is. The bound mode revisits
// until its bound holds, or says it cannot be reached.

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
  for (auto& [cam, k] : c->state.intrinsics) k.covariance.diagonal().head<4>() << 36, 36, 16, 16;
  AdaptiveOptions tight;
  tight.bound_sigma3_m = 1e-6;  // far below any camera's noise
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
  EXPECT_THROW(ParseInformationCriterion("e"), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
