// Rotate-then-translate paths through waypoints.

#include "camnet/world/motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "camnet/odometry/odometry_model.h"
#include "camnet/world/grid_planner.h"

namespace camnet {
namespace {

TEST(Motion, StepsReachEveryWaypointWithBoundedSteps) {
  const Pose2 start{1.0, -2.0, 0.3};
  const std::vector<Eigen::Vector2d> waypoints = {{4.0, -2.0}, {4.0, 1.25}, {1.0, -2.0}};
  const double step = 0.1;
  const std::vector<Pose2> steps = StepsThroughWaypoints(start, waypoints, step);
  Pose2 pose = start;
  std::size_t next = 0;
  double driven = 0.0;
  for (const Pose2& s : steps) {
    double dtheta = 0, d = 0;
    TurnAndDistanceFromIncrement(s, &dtheta, &d);
    EXPECT_GT(d, 0.0);
    EXPECT_LE(d, step + 1e-12);
    // Rotate-then-translate: the increment's translation lies along its new heading.
    EXPECT_NEAR(s.x * std::sin(s.theta) - s.y * std::cos(s.theta), 0.0, 1e-15);
    driven += d;
    pose = Compose(pose, s);
    if (next < waypoints.size() &&
        (Eigen::Vector2d(pose.x, pose.y) - waypoints[next]).norm() < 1e-9) {
      ++next;
    }
  }
  EXPECT_EQ(next, waypoints.size()) << "every waypoint is hit exactly, in order";
  std::vector<Eigen::Vector2d> polyline = {Eigen::Vector2d(start.x, start.y)};
  polyline.insert(polyline.end(), waypoints.begin(), waypoints.end());
  EXPECT_NEAR(driven, PolylineLength(polyline), 1e-9);
  // Leg lengths 3, 3.25 and ~4.43 m need ceil(L / 0.1) steps each.
  EXPECT_EQ(steps.size(),
            30u + 33u + static_cast<std::size_t>(std::ceil(std::hypot(3.0, 3.25) / 0.1)));
}

TEST(Motion, TurnIsMergedIntoTheFirstStepOfEachLeg) {
  const std::vector<Pose2> steps =
      StepsThroughWaypoints(Pose2{0, 0, 0}, {{1.0, 0.0}, {1.0, 1.0}}, 0.5);
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_NEAR(steps[0].theta, 0.0, 1e-15);
  EXPECT_NEAR(steps[2].theta, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(steps[3].theta, 0.0, 1e-15);
}

TEST(Motion, DuplicateWaypointsAreSkipped) {
  const std::vector<Pose2> steps = StepsThroughWaypoints(Pose2{}, {{0.0, 0.0}, {0.0, 0.0}}, 0.1);
  EXPECT_TRUE(steps.empty());
}

TEST(Motion, StepDurationAddsTurnAndDrive) {
  MotionOptions o;
  o.speed_mps = 0.5;
  o.turn_rate_rad_s = 1.0;
  EXPECT_EQ(StepDurationNs(IncrementFromTurnAndDistance(0.5, 0.25), o), 1'000'000'000);
  EXPECT_EQ(StepDurationNs(Pose2{}, o), 1) << "never zero, so record times increase";
  o.speed_mps = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
