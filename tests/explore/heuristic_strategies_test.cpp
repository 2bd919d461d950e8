// The paper's three strategies decide from what the robot knows: Depth-first goes on to the
// nearest unexplored edge; after a new camera Return-to-Nearest drives to the nearest other
// mapped camera and Return-to-Origin to the first one; both then go on exploring.

#include <gtest/gtest.h>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/explore/strategy.h"

namespace camnet {
namespace {

// A line 0 -(e0, 2 m)- 1 -(e1, 3 m)- 2 -(e2, 4 m)- 3, driven to node 2, plus a branch at node
// 1 (e3, 10 m) not yet driven. Cameras found at 0 (origin), 1 and 2 (just now).
ExplorationState LineState() {
  ExplorationState s;
  s.graph.Visit(0, {{0, 2.0}});
  s.graph.Visit(1, {{0, 2.0}, {1, 3.0}, {3, 10.0}});
  s.graph.Drove(0, 0, 1);
  s.graph.Visit(2, {{1, 3.0}, {2, 4.0}});
  s.graph.Drove(1, 1, 2);
  s.node = 2;
  s.origin_node = 0;
  s.camera_node = {{10, 0}, {11, 1}, {12, 2}};
  s.new_camera = 12;
  return s;
}

const Ekf& AnyBelief() {
  static const Ekf ekf(Pose2{}, Mat3::Zero(), 0);
  return ekf;
}

TEST(HeuristicStrategies, DepthFirstGoesOnToTheNearestUnexploredEdge) {
  auto depth = MakeHeuristicStrategy("depth");
  const std::optional<Plan> plan = depth->Next(LineState(), AnyBelief());
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->route.edges, (std::vector<int>{2}));  // on from node 2, no return
  EXPECT_DOUBLE_EQ(plan->route.length_m, 4.0);
  EXPECT_FALSE(depth->NeedsBelief());
}

TEST(HeuristicStrategies, DepthFirstBacktracksToTheNearestFrontier) {
  ExplorationState s = LineState();
  s.graph.Visit(3, {{2, 4.0}});
  s.graph.Drove(2, 2, 3);
  s.node = 3;
  const std::optional<Plan> plan = MakeHeuristicStrategy("depth")->Next(s, AnyBelief());
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->route.edges, (std::vector<int>{2, 1, 3}));  // back to node 1, then the branch
  EXPECT_DOUBLE_EQ(plan->route.length_m, 17.0);
}

TEST(HeuristicStrategies, ReturnToNearestRelocalizesAtTheClosestOtherCamera) {
  const std::optional<Plan> plan = MakeHeuristicStrategy("nearest")->Next(LineState(), AnyBelief());
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->route.edges, (std::vector<int>{1}));  // to camera 11 at node 1
  EXPECT_NE(plan->reason.find("relocalize at node 1"), std::string::npos);
}

TEST(HeuristicStrategies, ReturnToOriginRelocalizesAtTheFirstCamera) {
  const std::optional<Plan> plan = MakeHeuristicStrategy("origin")->Next(LineState(), AnyBelief());
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->route.edges, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(plan->route.length_m, 5.0);
}

TEST(HeuristicStrategies, WithoutANewCameraTheyExploreAndWhenAllIsDrivenTheyStop) {
  ExplorationState s = LineState();
  s.new_camera.reset();
  EXPECT_EQ(MakeHeuristicStrategy("origin")->Next(s, AnyBelief())->route.edges,
            (std::vector<int>{2}));
  ExplorationState done;
  done.graph.Visit(0, {{0, 1.0}});
  done.graph.Visit(1, {{0, 1.0}});
  done.graph.Drove(0, 0, 1);
  for (const std::string& name : HeuristicStrategyNames()) {
    EXPECT_FALSE(MakeHeuristicStrategy(name)->Next(done, AnyBelief()).has_value()) << name;
  }
  EXPECT_THROW(MakeHeuristicStrategy("random"), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
