// Floor plans from occupancy bitmaps: cell geometry with per-axis scale, line
// of sight through the grid, inflation, and A* paths. The Player/Stage
// hospital section is used when ../shared/data is present.

#include "camnet/world/floor_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "camnet/config/config_node.h"
#include "camnet/world/grid_planner.h"
#include "test_support.h"

namespace camnet {
namespace {

// 20 x 10 cells of 0.1 x 0.2 m (non-square on purpose) with a wall column at
// col 10 from row 0 to row 7 (the bottom two rows, y < 0.4 m, stay open).
FloorPlan WallWithGap() {
  const int w = 20, h = 10;
  std::vector<std::uint8_t> cells(w * h, 0);
  for (int r = 0; r <= 7; ++r) cells[r * w + 10] = 1;
  return FloorPlan(w, h, cells, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(-1.0, 5.0));
}

TEST(FloorPlan, CellsMapToTheWorldWithPerAxisScale) {
  const FloorPlan plan = WallWithGap();
  EXPECT_NEAR(plan.size_m().x(), 2.0, 1e-12);
  EXPECT_NEAR(plan.size_m().y(), 2.0, 1e-12);
  // Row 0 is the top (+y) edge: its centre is 0.1 m below the top at y = 5 + 2.
  const Eigen::Vector2d c = plan.CellCenter(10, 0);
  EXPECT_NEAR(c.x(), -1.0 + 1.05, 1e-12);
  EXPECT_NEAR(c.y(), 5.0 + 1.9, 1e-12);
  int col = 0, row = 0;
  plan.CellOf(c, &col, &row);
  EXPECT_EQ(col, 10);
  EXPECT_EQ(row, 0);
  EXPECT_FALSE(plan.IsFree(c));
  EXPECT_TRUE(plan.IsFree(c + Eigen::Vector2d(0.1, 0.0)));
  EXPECT_FALSE(plan.IsFree(Eigen::Vector2d(-5, 5.5))) << "outside the image is wall";
}

TEST(FloorPlan, WallsBlockLinesOfSight) {
  const FloorPlan plan = WallWithGap();
  const Eigen::Vector2d left(-0.5, 6.5), right(0.7, 6.5);
  EXPECT_TRUE(plan.SegmentBlocked(left, right));
  EXPECT_TRUE(plan.Blocks(Eigen::Vector3d(left.x(), left.y(), 0.5),
                          Eigen::Vector3d(right.x(), right.y(), 2.2)))
      << "walls are taller than any camera";
  // Through the gap at the bottom (y in [5.0, 5.4)).
  EXPECT_FALSE(plan.SegmentBlocked(Eigen::Vector2d(-0.5, 5.2), Eigen::Vector2d(0.7, 5.2)));
  EXPECT_FALSE(plan.SegmentBlocked(left, Eigen::Vector2d(-0.2, 5.1)));
  // A diagonal through the exact corner where two wall cells touch is blocked:
  // walls meeting at a corner leave no gap to see through.
  std::vector<std::uint8_t> cells(4, 0);
  cells[1] = 1;  // row 0 (top), col 1: top-right
  cells[2] = 1;  // row 1, col 0: bottom-left
  const FloorPlan diagonal(2, 2, cells, Eigen::Vector2d(1, 1));
  EXPECT_TRUE(diagonal.SegmentBlocked(Eigen::Vector2d(0.5, 1.5), Eigen::Vector2d(1.5, 0.5)));
  EXPECT_FALSE(diagonal.SegmentBlocked(Eigen::Vector2d(0.2, 1.5), Eigen::Vector2d(0.8, 1.7)));
}

TEST(FloorPlan, InflationGrowsWallsByTheRadiusPerAxis) {
  const FloorPlan plan = WallWithGap();
  // 0.25 m: 2 cells sideways (0.1 m cells), 1 cell up/down (0.2 m cells).
  const FloorPlan grown = plan.Inflated(0.25);
  EXPECT_TRUE(grown.Occupied(8, 3));
  EXPECT_TRUE(grown.Occupied(12, 3));
  EXPECT_FALSE(grown.Occupied(7, 3));
  EXPECT_TRUE(grown.Occupied(10, 8)) << "the wall end grows down by one 0.2 m cell";
  EXPECT_TRUE(grown.Occupied(5, 9)) << "the image border is a wall too";
  EXPECT_FALSE(grown.Occupied(5, 5));
}

TEST(GridPlanner, GoesAroundTheWallThroughTheGap) {
  const FloorPlan plan = WallWithGap();
  const Eigen::Vector2d start(-0.5, 6.5), goal(0.7, 6.5);
  const auto path = PlanGridPath(plan, start, goal);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->front(), start);
  EXPECT_EQ(path->back(), goal);
  for (std::size_t i = 1; i < path->size(); ++i) {
    EXPECT_FALSE(plan.SegmentBlocked((*path)[i - 1], (*path)[i])) << "leg " << i;
  }
  // It must dip below the wall end (y < 5.4) to cross.
  double lowest = 1e9;
  for (const auto& p : *path) lowest = std::min(lowest, p.y());
  EXPECT_LT(lowest, 5.4);
  EXPECT_GT(PolylineLength(*path), (goal - start).norm() + 1.0);
}

TEST(GridPlanner, ReportsUnreachableGoalsAndWallEndpoints) {
  std::vector<std::uint8_t> cells(10 * 5, 0);
  for (int r = 0; r < 5; ++r) cells[r * 10 + 5] = 1;  // a full-height wall
  const FloorPlan plan(10, 5, cells, Eigen::Vector2d(1, 1));
  EXPECT_FALSE(
      PlanGridPath(plan, Eigen::Vector2d(1.5, 2.5), Eigen::Vector2d(8.5, 2.5)).has_value());
  EXPECT_THROW(PlanGridPath(plan, Eigen::Vector2d(5.5, 2.5), Eigen::Vector2d(8.5, 2.5)),
               std::invalid_argument);
}

TEST(FloorPlan, LoadsTheShippedPlan) {
  const FloorPlan plan =
      FloorPlan::Load(testing::SourceDir() / "datasets" / "small_office" / "floor_plan.png",
                      Eigen::Vector2d(0.05, 0.05));
  EXPECT_EQ(plan.width(), 240);
  EXPECT_EQ(plan.height(), 160);
  EXPECT_FALSE(plan.IsFree(Eigen::Vector2d(6.0, 6.0))) << "the dividing wall at x = 6";
  EXPECT_TRUE(plan.IsFree(Eigen::Vector2d(6.0, 2.0))) << "its door";
  // Rooms on either side of the wall cannot see each other except through the door.
  EXPECT_TRUE(plan.SegmentBlocked(Eigen::Vector2d(4.5, 6.0), Eigen::Vector2d(8.0, 6.0)));
  EXPECT_FALSE(plan.SegmentBlocked(Eigen::Vector2d(4.5, 2.0), Eigen::Vector2d(8.0, 2.0)));
  EXPECT_THROW(FloorPlan::Load("/nonexistent/plan.png", Eigen::Vector2d(1, 1)), ConfigError);
}

// The Stage hospital section, scaled as its README derives from Stage's
// rules: 0.03697 m/px in x and 0.04063 m/px in y (non-square pixels).
TEST(FloorPlan, HospitalSectionPathsAreCollisionFree) {
  CAMNET_REQUIRE_SHARED_DATA("stage_hospital");
  const FloorPlan plan =
      FloorPlan::Load(shared_data_dir / "stage_hospital" / "hospital_section.png",
                      Eigen::Vector2d(0.03697, 0.04063));
  EXPECT_EQ(plan.width(), 1086);
  EXPECT_EQ(plan.height(), 443);
  EXPECT_NEAR(plan.size_m().x(), 40.15, 0.05);
  EXPECT_NEAR(plan.size_m().y(), 18.0, 0.05);
  const FloorPlan free_space = plan.Inflated(0.3);
  // Points picked on the image (pixel col, row): the long east-west corridor
  // at row 140, and a room at the bottom left.
  auto at_pixel = [&](int col, int row) { return plan.CellCenter(col, row); };
  const Eigen::Vector2d corridor_west = at_pixel(60, 140);
  const Eigen::Vector2d corridor_east = at_pixel(1000, 140);
  const Eigen::Vector2d room = at_pixel(300, 320);
  for (const Eigen::Vector2d& p : {corridor_west, corridor_east, room}) {
    ASSERT_TRUE(free_space.IsFree(p)) << p.transpose();
  }
  for (const auto& [a, b] : {std::pair{corridor_west, corridor_east},
                             std::pair{corridor_west, room}, std::pair{room, corridor_east}}) {
    const auto path = PlanGridPath(free_space, a, b);
    ASSERT_TRUE(path.has_value()) << a.transpose() << " -> " << b.transpose();
    EXPECT_GE(PolylineLength(*path), (b - a).norm() - 1e-9);
    for (std::size_t i = 1; i < path->size(); ++i) {
      EXPECT_FALSE(free_space.SegmentBlocked((*path)[i - 1], (*path)[i])) << "leg " << i;
    }
  }
  // The room is closed off from the corridor by walls: no straight view, and
  // the path through its door is longer than the straight line.
  EXPECT_TRUE(plan.SegmentBlocked(corridor_west, room));
  EXPECT_GT(PolylineLength(*PlanGridPath(free_space, corridor_west, room)),
            (room - corridor_west).norm() + 0.5);
  // Along the corridor the view is open.
  EXPECT_FALSE(plan.SegmentBlocked(at_pixel(200, 140), at_pixel(400, 140)));
}

// Points far outside the plan (or not finite) are outside, with no cell index out of int's
// range (the asan build's UBSan checks the conversion).
TEST(FloorPlan, PointsFarOutsideOrNotFiniteAreOutside) {
  const FloorPlan plan(4, 3, std::vector<std::uint8_t>(12, 0), Eigen::Vector2d(0.5, 0.5));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(1e67, 0.5), Eigen::Vector2d(-1e67, 0.5), Eigen::Vector2d(0.5, 1e300),
        Eigen::Vector2d(0.5, -1e300), Eigen::Vector2d(nan, 0.5), Eigen::Vector2d(0.5, nan)}) {
    EXPECT_FALSE(plan.IsFree(p)) << p.transpose();
    EXPECT_TRUE(plan.SegmentBlocked(Eigen::Vector2d(1.0, 0.7), p)) << p.transpose();
    EXPECT_TRUE(plan.SegmentBlocked(p, Eigen::Vector2d(1.0, 0.7))) << p.transpose();
    EXPECT_EQ(plan.Clearance(p, 1e9), 0.0) << p.transpose();
  }
  EXPECT_TRUE(plan.IsFree(Eigen::Vector2d(1.0, 0.7)));
  EXPECT_FALSE(plan.SegmentBlocked(Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(1.9, 1.4)));
  // The clearance search stops at the plan's size: every cell past the image is a wall.
  EXPECT_NEAR(plan.Clearance(Eigen::Vector2d(1.0, 0.7), 1e9), 1.0, 1e-12);
}

}  // namespace
}  // namespace camnet
