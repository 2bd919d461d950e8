// LoadTarget: the YAML forms (explicit panels, grids, plates) and the error
// messages, each naming the file, line and key of the problem.

#include "camnet/target/target_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "camnet/config/config_node.h"

namespace camnet {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadTargetFromString(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

// The error starts with "bad.yaml:<line>:" and contains `what`.
void ExpectError(const std::string& yaml, int line, const std::string& what) {
  const std::string message = ErrorOf(yaml);
  EXPECT_EQ(message.rfind("bad.yaml:" + std::to_string(line) + ":", 0), 0u) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
}

constexpr const char* kOnePanel = R"(family: tag36h11
panels:
  - name: front
    size: [0.2, 0.2]
    pose: {xyz: [0.1, 0.0, 0.5], facing_yaw_deg: 0}
    tags:
      - {id: 0, center: [0.0, 0.0], size: 0.05}
      - {id: 1, center: [0.0, 0.065], size: 0.02}
)";

TEST(LoadTarget, ExplicitVerticalPanel) {
  const TargetModel target = LoadTargetFromString(kOnePanel, "one.yaml");
  ASSERT_EQ(target.panels().size(), 1u);
  EXPECT_EQ(target.panels()[0].name, "front");
  EXPECT_EQ(target.panels()[0].tag_ids, (std::vector<int>{0, 1}));
  // Facing +x, a viewer at x > 0.1 looking back has +y (robot left) on their right.
  const auto corners = target.CornersInRobot(0);
  const std::array<Eigen::Vector3d, 4> expected = {
      Eigen::Vector3d(0.1, -0.025, 0.475), Eigen::Vector3d(0.1, 0.025, 0.475),
      Eigen::Vector3d(0.1, 0.025, 0.525), Eigen::Vector3d(0.1, -0.025, 0.525)};
  for (int c = 0; c < 4; ++c) EXPECT_LT((corners[c] - expected[c]).norm(), 1e-12) << c;
}

TEST(LoadTarget, RollPitchYawIsZyx) {
  // Rz(90) Rx(90) maps panel x -> robot y, y -> z, z -> x: the same panel as facing_yaw_deg 0.
  std::string yaml = kOnePanel;
  yaml.replace(yaml.find("facing_yaw_deg: 0"), 17, "rpy_deg: [90, 0, 90]");
  const TargetModel a = LoadTargetFromString(kOnePanel, "a.yaml");
  const TargetModel b = LoadTargetFromString(yaml, "b.yaml");
  for (const int id : {0, 1}) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_LT((a.CornersInRobot(id)[c] - b.CornersInRobot(id)[c]).norm(), 1e-12);
    }
  }
  // rpy = 0: lying flat, printed face up.
  yaml.replace(yaml.find("rpy_deg: [90, 0, 90]"), 20, "rpy_deg: [0, 0, 0]");
  const TargetModel flat = LoadTargetFromString(yaml, "flat.yaml");
  EXPECT_LT((flat.CornersInRobot(0)[2] - Eigen::Vector3d(0.125, 0.025, 0.5)).norm(), 1e-12);
}

TEST(LoadTarget, GridExpandsInReadingOrder) {
  const TargetModel target = LoadTargetFromString(R"(family: tag36h11
panels:
  - size: [0.3, 0.2]
    pose: {xyz: [0.0, 0.0, 0.5], facing_yaw_deg: 90}
    tags: {grid: {rows: 2, cols: 3, tag_size: 0.04, gap: 0.02, first_id: 10, center: [0.01, -0.01]}}
)",
                                                  "grid.yaml");
  ASSERT_EQ(target.NumTags(), 6u);
  EXPECT_EQ(target.panels()[0].name, "panel0");
  // Pitch 0.06: columns at x = 0.01 + {-0.06, 0, 0.06}, rows at y = -0.01 + {0.03, -0.03}.
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) {
      const TargetTag* tag = target.FindTag(10 + 3 * r + c);
      ASSERT_NE(tag, nullptr);
      EXPECT_NEAR(tag->center_panel.x(), 0.01 + 0.06 * (c - 1), 1e-12);
      EXPECT_NEAR(tag->center_panel.y(), -0.01 + (r == 0 ? 0.03 : -0.03), 1e-12);
      EXPECT_DOUBLE_EQ(tag->size, 0.04);
    }
  }
}

TEST(LoadTarget, PlatesComeBeforeExplicitPanels) {
  const TargetModel target = LoadTargetFromString(R"(family: tag36h11
plates:
  azimuths_deg: [0, 180]
  thickness: 0.01
  bottom_z: 0.3
  panel_size: [0.1, 0.1]
  first_id: 100
  grid: {rows: 1, cols: 1, tag_size: 0.05}
panels:
  - name: top
    size: [0.1, 0.1]
    pose: {xyz: [0.0, 0.3, 0.5], rpy_deg: [0, 0, 0]}
    tags: [{id: 0, center: [0, 0], size: 0.05}]
)",
                                                  "mixed.yaml");
  ASSERT_EQ(target.panels().size(), 5u);
  EXPECT_EQ(target.panels()[0].name, "plate0_ccw");
  EXPECT_EQ(target.panels()[3].name, "plate1_cw");
  EXPECT_EQ(target.panels()[3].tag_ids, (std::vector<int>{103}));
  EXPECT_EQ(target.panels()[4].name, "top");
  // plate0_ccw faces +y, 5 mm off the x axis, its centre 5 cm out and 5 cm above bottom_z.
  const Eigen::Isometry3d& T = target.panels()[0].T_robot_panel;
  EXPECT_LT((T.translation() - Eigen::Vector3d(0.05, 0.005, 0.35)).norm(), 1e-12);
  EXPECT_LT((T.linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(LoadTarget, ReadsFilesAndNamesThemInErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "camnet_target_config_test";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.yaml";
  std::ofstream(good) << kOnePanel;
  EXPECT_EQ(LoadTarget(good).NumTags(), 2u);

  const auto bad = dir / "bad_family.yaml";
  std::ofstream(bad) << "family: tag16h5\npanels: []\n";
  try {
    LoadTarget(bad);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ":1:9: family: unsupported tag family", 0),
              0u)
        << e.what();
  }
  EXPECT_THROW(LoadTarget(dir / "missing.yaml"), ConfigError);
  std::filesystem::remove_all(dir);
}

TEST(LoadTargetErrors, UnknownMissingAndMistypedKeys) {
  ExpectError("famly: tag36h11\npanels: []\n", 1, "unknown key 'famly'");
  ExpectError("family: tag36h11\n", 1, "expected 'plates' and/or 'panels'");
  ExpectError(R"(family: tag36h11
panels:
  - name: front
    pose: {xyz: [0.1, 0.0, 0.5], facing_yaw_deg: 0}
    tags: [{id: 0, center: [0.0, 0.0], size: 0.05}]
)",
              3, "panels[0]: missing key 'size'");
  ExpectError(R"(family: tag36h11
panels:
  - name: front
    size: [0.2, wide]
)",
              4, "panels[0].size[1]: expected a number, got 'wide'");
  ExpectError(R"(family: tag36h11
panels:
  - name: front
    size: [0.2, 0.2]
    pose: {xyz: [0.1, 0.0, 0.5], facing_yaw_deg: 0, rpy_deg: [0, 0, 0]}
)",
              5, "panels[0].pose: give exactly one of 'rpy_deg' or 'facing_yaw_deg'");
  ExpectError(R"(family: tag36h11
panels:
  - name: front
    size: [0.2, 0.2]
    pose: {xyz: [0.1, 0.0, 0.5], facing_yaw_deg: 0}
    tags:
      - {id: 0, centre: [0.0, 0.0], size: 0.05}
)",
              7, "unknown key 'centre'");
  ExpectError(R"(family: tag36h11
panels:
  - name: front
    size: [0.2, 0.2]
    pose: {xyz: [0.1, 0.0, 0.5], facing_yaw_deg: 0}
    tags:
      grid: {rows: 3, cols: 3, tag_size: 0.05}
)",
              7, "panels[0].tags.grid: missing key 'first_id'");
  ExpectError(R"(family: tag36h11
panels:
  - name: front
    size: [0.2, 0.2]
    pose: {xyz: [0.1, 0.0, 0.5], facing_yaw_deg: 0}
    tags: 3
)",
              6, "expected a list of tags or a mapping");
}

TEST(LoadTargetErrors, UnsupportedFamily) {
  std::string yaml = kOnePanel;
  yaml.replace(0, 16, "family: tag25h9");
  ExpectError(yaml, 1, "family: unsupported tag family 'tag25h9' (supported: tag36h11)");
}

TEST(LoadTargetErrors, TagIds) {
  std::string duplicate = kOnePanel;
  duplicate.replace(duplicate.find("{id: 1"), 6, "{id: 0");
  ExpectError(duplicate, 8, "duplicate tag id 0 (already on panel 'front')");
  std::string out_of_family = kOnePanel;
  out_of_family.replace(out_of_family.find("{id: 1"), 6, "{id: 600");
  ExpectError(out_of_family, 8, "tag id 600 is outside tag36h11 (0..586)");
}

TEST(LoadTargetErrors, TagOutsideItsPanelOrOnAnotherTag) {
  std::string outside = kOnePanel;
  // 0.05 m black square + white border = 0.0625 m: reaches x = 0.09 + 0.03125 > 0.1.
  outside.replace(outside.find("center: [0.0, 0.0]"), 18, "center: [0.09, 0.0]");
  ExpectError(outside, 7, "tag 0 (with its white border) extends outside panel 'front'");
  std::string crowded = kOnePanel;
  crowded.replace(crowded.find("[0.0, 0.065]"), 12, "[0.0, 0.04]");
  ExpectError(crowded, 8, "tag 1 (with its white border) overlaps tag 0 on panel 'front'");
}

TEST(LoadTargetErrors, OverlappingPanels) {
  ExpectError(std::string(kOnePanel) + R"(  - name: side
    size: [0.2, 0.2]
    pose: {xyz: [0.1, 0.0, 0.5], facing_yaw_deg: 90}
    tags: [{id: 5, center: [0.0, 0.0], size: 0.05}]
)",
              9, "panel 'side' and panel 'front' are intersecting along a 200.0 mm segment");
  ExpectError(std::string(kOnePanel) + R"(  - name: twin
    size: [0.2, 0.2]
    pose: {xyz: [0.1, 0.15, 0.5], facing_yaw_deg: 0}
    tags: [{id: 5, center: [0.0, 0.0], size: 0.05}]
)",
              9, "panel 'twin' and panel 'front' are coplanar and overlapping");
  ExpectError(std::string(kOnePanel) + R"(  - name: front
    size: [0.2, 0.2]
    pose: {xyz: [-0.1, 0.0, 0.5], facing_yaw_deg: 180}
    tags: [{id: 5, center: [0.0, 0.0], size: 0.05}]
)",
              9, "duplicate panel name 'front'");
}

TEST(LoadTargetErrors, PlatesWithoutRoomAtTheAxis) {
  // With no inner gap, the faces on either side of each 100-140 degree wedge
  // meet a few millimetres from the axis.
  ExpectError(R"(family: tag36h11
plates:
  azimuths_deg:
    - 0
    - 100
    - 220
  thickness: 0.006
  inner_gap: 0.0
  bottom_z: 0.35
  panel_size: [0.2159, 0.2794]
  grid: {rows: 3, cols: 3, tag_size: 0.055, gap: 0.015}
)",
              5, "panel 'plate1_cw' and panel 'plate0_ccw' are intersecting along a 279.4 mm");
  ExpectError(R"(family: tag36h11
plates:
  azimuths_deg: [0, 100, 220]
  thickness: 0
  bottom_z: 0.35
  panel_size: [0.2159, 0.2794]
  grid: {rows: 3, cols: 3, tag_size: 0.055, gap: 0.015}
)",
              4, "plates.thickness: must be positive");
}

}  // namespace
}  // namespace camnet
