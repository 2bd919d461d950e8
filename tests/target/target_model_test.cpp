// TargetModel: corner conventions, lookups and the validation that rejects
// physically impossible targets.

#include "camnet/target/target_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>

namespace camnet {
namespace {

constexpr double kPi = std::numbers::pi;

// A vertical panel facing azimuth `yaw` (x = viewer's right, y = up), written
// out from the definition rather than through the library's helpers.
Eigen::Isometry3d VerticalPose(double yaw, const Eigen::Vector3d& center) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0);
  T.linear().col(1) = Eigen::Vector3d::UnitZ();
  T.linear().col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  T.translation() = center;
  return T;
}

TargetPanel Panel(int index, const std::string& name, const Eigen::Isometry3d& T, double w,
                  double h, std::vector<int> ids) {
  TargetPanel panel;
  panel.index = index;
  panel.name = name;
  panel.T_robot_panel = T;
  panel.width = w;
  panel.height = h;
  panel.tag_ids = std::move(ids);
  return panel;
}

// Two panels, one tag each; the second panel's pose is the parameter.
TargetModel TwoPanels(const Eigen::Isometry3d& T_robot_b, double w = 0.2, double h = 0.2) {
  std::vector<TargetPanel> panels = {Panel(0, "a", VerticalPose(0, {0.1, 0, 0.5}), w, h, {0}),
                                     Panel(1, "b", T_robot_b, w, h, {1})};
  std::vector<TargetTag> tags = {MakeTargetTag(0, 0, {0, 0}, 0.05),
                                 MakeTargetTag(1, 1, {0, 0}, 0.05)};
  return TargetModel("tag36h11", panels, tags);
}

std::string InvalidMessage(const std::function<void()>& build) {
  try {
    build();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(MakeTargetTag, CornersFollowAprilTagDetectionOrder) {
  const TargetTag tag = MakeTargetTag(7, 2, {0.03, -0.02}, 0.05);
  EXPECT_EQ(tag.id, 7);
  EXPECT_EQ(tag.panel, 2);
  // Bottom-left, bottom-right, top-right, top-left with panel y up.
  const std::array<Eigen::Vector3d, 4> expected = {
      Eigen::Vector3d(0.005, -0.045, 0), Eigen::Vector3d(0.055, -0.045, 0),
      Eigen::Vector3d(0.055, 0.005, 0), Eigen::Vector3d(0.005, 0.005, 0)};
  for (int c = 0; c < 4; ++c) EXPECT_LT((tag.corners_panel[c] - expected[c]).norm(), 1e-15) << c;
  // Counter-clockwise seen from the front: the winding normal is +z (out of the face).
  const Eigen::Vector3d winding = (tag.corners_panel[1] - tag.corners_panel[0])
                                      .cross(tag.corners_panel[3] - tag.corners_panel[0]);
  EXPECT_GT(winding.z(), 0);
}

TEST(TargetModel, LooksUpTagsAndMapsCornersIntoTheRobotFrame) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  Eigen::Isometry3d T_robot_b = Eigen::Isometry3d::Identity();
  T_robot_b.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                       VerticalPose(angle(rng), Eigen::Vector3d::Zero()).linear();
  T_robot_b.translation() = Eigen::Vector3d(-0.4, 0.3, 0.6);
  const TargetModel target = TwoPanels(T_robot_b);

  EXPECT_EQ(target.family(), "tag36h11");
  EXPECT_EQ(target.NumTags(), 2u);
  EXPECT_EQ(target.NumCorners(), 8u);
  EXPECT_EQ(target.FindTag(5), nullptr);
  ASSERT_NE(target.FindTag(1), nullptr);
  EXPECT_EQ(target.FindTag(1)->panel, 1);
  EXPECT_THROW(target.CornersInRobot(5), std::out_of_range);

  const auto corners = target.CornersInRobot(1);
  const Eigen::Matrix3d R = T_robot_b.linear();
  const std::array<Eigen::Vector2d, 4> xy = {
      Eigen::Vector2d(-0.025, -0.025), Eigen::Vector2d(0.025, -0.025),
      Eigen::Vector2d(0.025, 0.025), Eigen::Vector2d(-0.025, 0.025)};
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d expected =
        T_robot_b.translation() + xy[c].x() * R.col(0) + xy[c].y() * R.col(1);
    EXPECT_LT((corners[c] - expected).norm(), 1e-12) << c;
  }

  const auto [lo, hi] = target.ExtentInRobot();
  for (const int id : {0, 1}) {
    for (const Eigen::Vector3d& p : target.CornersInRobot(id)) {
      EXPECT_TRUE((p.array() >= lo.array() - 1e-15).all() &&
                  (p.array() <= hi.array() + 1e-15).all());
    }
  }
  // Tight: every bound is reached by some corner.
  for (int axis = 0; axis < 3; ++axis) {
    bool reaches_lo = false, reaches_hi = false;
    for (const int id : {0, 1}) {
      for (const Eigen::Vector3d& p : target.CornersInRobot(id)) {
        reaches_lo = reaches_lo || p[axis] == lo[axis];
        reaches_hi = reaches_hi || p[axis] == hi[axis];
      }
    }
    EXPECT_TRUE(reaches_lo && reaches_hi) << "axis " << axis;
  }
}

TEST(TargetModel, PanelsTouchingAlongAnEdgeAreAccepted) {
  // Panel b shares panel a's right edge (seen from a's front) at 90 degrees: a
  // corner of a box.
  const Eigen::Vector3d edge_mid(0.1, 0.1, 0.5);
  EXPECT_NO_THROW(TwoPanels(VerticalPose(kPi / 2, edge_mid + Eigen::Vector3d(-0.1, 0, 0))));
  // Coplanar neighbours sharing an edge.
  EXPECT_NO_THROW(TwoPanels(VerticalPose(0, {0.1, 0.2, 0.5})));
  // Parallel, 6 mm apart, back to back: the two faces of one plate.
  EXPECT_NO_THROW(TwoPanels(VerticalPose(kPi, {0.094, 0, 0.5})));
}

TEST(TargetModel, RejectsIntersectingPanels) {
  // Crossing through both centres at 90 degrees.
  EXPECT_NE(InvalidMessage([] {
              TwoPanels(VerticalPose(kPi / 2, {0.1, 0, 0.5}));
            }).find("intersecting along a 200.0 mm segment through both faces"),
            std::string::npos);
  // Butting into the middle of a's face (a T seen from above).
  const std::string t_junction = InvalidMessage([] {
    TwoPanels(VerticalPose(kPi / 2, {0.2, 0.0, 0.5}));
  });
  EXPECT_NE(t_junction.find("through the face of 'a'"), std::string::npos) << t_junction;
  // Coplanar, half overlapping: 0.1 x 0.2 m = 200 cm^2 in common.
  const std::string coplanar = InvalidMessage([] { TwoPanels(VerticalPose(0, {0.1, 0.1, 0.5})); });
  EXPECT_NE(coplanar.find("coplanar and overlapping (200.0 cm^2"), std::string::npos) << coplanar;
  // Back to back with no thickness: the same plane.
  EXPECT_NE(InvalidMessage([] {
              TwoPanels(VerticalPose(kPi, {0.1, 0, 0.5}));
            }).find("coplanar"),
            std::string::npos);
}

TEST(TargetModel, RejectsInconsistentInput) {
  const auto T = VerticalPose(0, {0.1, 0, 0.5});
  const auto build = [&](std::string family, std::vector<TargetPanel> panels,
                         std::vector<TargetTag> tags) {
    return InvalidMessage([&] { TargetModel(family, panels, tags); });
  };
  const TargetTag tag0 = MakeTargetTag(0, 0, {0, 0}, 0.05);
  const TargetPanel panel = Panel(0, "a", T, 0.2, 0.2, {0});

  EXPECT_NE(build("tag25h9", {panel}, {tag0}).find("unsupported tag family 'tag25h9'"),
            std::string::npos);
  EXPECT_NE(build("tag36h11", {}, {}).find("at least one panel"), std::string::npos);
  EXPECT_NE(build("tag36h11", {Panel(0, "a", T, 0.2, 0.2, {})}, {}).find("at least one tag"),
            std::string::npos);
  EXPECT_NE(build("tag36h11", {Panel(1, "a", T, 0.2, 0.2, {0})}, {tag0}).find("index 1"),
            std::string::npos);
  EXPECT_NE(build("tag36h11", {Panel(0, "a", T, 0.2, 0.2, {0, 0})},
                  {tag0, MakeTargetTag(0, 0, {0.07, 0}, 0.05)})
                .find("duplicate tag id"),
            std::string::npos);
  EXPECT_NE(
      build("tag36h11", {Panel(0, "a", T, 0.2, 0.2, {587})}, {MakeTargetTag(587, 0, {0, 0}, 0.05)})
          .find("outside tag36h11 (0..586)"),
      std::string::npos);
  // 0.05 m black square -> 0.0625 m with the white border: 0.07 + 0.03125 > 0.1.
  EXPECT_NE(build("tag36h11", {panel}, {MakeTargetTag(0, 0, {0.07, 0}, 0.05)})
                .find("extends outside panel 'a'"),
            std::string::npos);
  EXPECT_NO_THROW(TargetModel("tag36h11", {panel}, {MakeTargetTag(0, 0, {0.06875, 0}, 0.05)}));
  EXPECT_NE(build("tag36h11", {Panel(0, "a", T, 0.2, 0.2, {0, 1})},
                  {tag0, MakeTargetTag(1, 0, {0.06, 0}, 0.05)})
                .find("overlaps tag 0"),
            std::string::npos);
  TargetTag moved = tag0;
  moved.center_panel.x() = 0.01;
  EXPECT_NE(build("tag36h11", {panel}, {moved}).find("corners disagree"), std::string::npos);
  EXPECT_NE(build("tag36h11", {Panel(0, "a", T, 0.2, 0.2, {})}, {tag0}).find("tag_ids"),
            std::string::npos);
  Eigen::Isometry3d scaled = T;
  scaled.linear() *= 1.01;
  EXPECT_NE(build("tag36h11", {Panel(0, "a", scaled, 0.2, 0.2, {0})}, {tag0}).find("orthonormal"),
            std::string::npos);
  Eigen::Isometry3d mirrored = T;
  mirrored.linear().col(0) *= -1;
  EXPECT_NE(build("tag36h11", {Panel(0, "a", mirrored, 0.2, 0.2, {0})}, {tag0}).find("reflection"),
            std::string::npos);
  EXPECT_NE(build("tag36h11",
                  {panel, Panel(1, "a", VerticalPose(kPi, {-0.3, 0, 0.5}), 0.2, 0.2, {})}, {tag0})
                .find("duplicate panel name"),
            std::string::npos);
}

}  // namespace
}  // namespace camnet
