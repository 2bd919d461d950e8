// A floor-plan world's `corridor_nodes`: cameras evenly spaced along the robot's path down a
// corridor, each moved across it to the nearest point with clearance, and a clear error where
// there is none or no path.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <fstream>
#include <string>
#include <utility>

#include "camnet/config/config_node.h"
#include "camnet/io/png.h"
#include "camnet/sim/scenario.h"
#include "test_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

constexpr double kCorridorMpp = 0.05;  // m per pixel

// A 30 x 3 m corridor with walls round it; `pillar_rows` rows of a 0.4 m pillar on the centre
// line at x = 15 m (from the top of the corridor down), or a wall across the whole corridor
// at x = 15 m with `blocked`.
fs::path CorridorDir(bool blocked) {
  const fs::path dir = fs::temp_directory_path() /
                       ("camnet_corridor_" + std::to_string(getpid()) + (blocked ? "_b" : ""));
  fs::create_directories(dir);
  GrayImage image;
  image.width = static_cast<int>(30.0 / kCorridorMpp);
  image.height = static_cast<int>(3.0 / kCorridorMpp);
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height, 255);
  const auto wall = [&](int row, int col) {
    image.pixels[static_cast<std::size_t>(row) * image.width + col] = 0;
  };
  for (int c = 0; c < image.width; ++c) {
    for (int r : {0, 1, image.height - 2, image.height - 1}) wall(r, c);
  }
  for (int r = 0; r < image.height; ++r) {
    for (int c : {0, 1, image.width - 2, image.width - 1}) wall(r, c);
  }
  // Centre line y = 1.5 m is row 30; the pillar covers y in [1.3, 1.7] m, x in [14.8, 15.2].
  const int c0 = static_cast<int>(14.8 / kCorridorMpp), c1 = static_cast<int>(15.2 / kCorridorMpp);
  const int r0 = blocked ? 0 : static_cast<int>((3.0 - 1.7) / kCorridorMpp);
  const int r1 = blocked ? image.height - 1 : static_cast<int>((3.0 - 1.3) / kCorridorMpp);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) wall(r, c);
  }
  WritePng(dir / "corridor.png", image);
  return dir;
}

std::string CorridorScenario(int count, const std::string& extra_world = "") {
  return "name: corridor\n"
         "target: " +
         (testing::SourceDir() / "config" / "target_paper.yaml").string() +
         "\n"
         "world:\n"
         "  type: floor_plan\n"
         "  image: corridor.png\n"
         "  metres_per_pixel: [0.05, 0.05]\n"
         "  robot_radius: 0.25\n"
         "  corridor_nodes: {count: " +
         std::to_string(count) +
         ", from: [3.0, 1.5], to: [27.0, 1.5], min_clearance: 0.2, max_offset: 1.2}\n" +
         extra_world +
         "route: {laps: 1, visit: all}\n"
         "calibration: {images: 20}\n";
}

fs::path Write(const fs::path& dir, const std::string& text) {
  const fs::path file = dir / "scenario.yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(CorridorNodes, EvenlySpacedAlongThePathAndMovedAcrossItOnlyWhereAWallIs) {
  const fs::path dir = CorridorDir(false);
  const Scenario s = LoadScenario(Write(dir, CorridorScenario(9)));
  ASSERT_TRUE(s.graph.has_value());
  ASSERT_EQ(s.graph->nodes.size(), 9u);
  ASSERT_TRUE(s.floor_plan);
  const FloorPlan inflated = s.floor_plan->Inflated(0.25);
  for (int k = 0; k < 9; ++k) {
    const Eigen::Vector2d p = s.graph->nodes[k];
    EXPECT_TRUE(inflated.IsFree(p)) << "node " << k;
    EXPECT_GE(inflated.Clearance(p, 0.2), 0.2) << "node " << k;
    // Along the corridor: the even spacing of the 24 m path (3 m), to a cell or two.
    EXPECT_NEAR(p.x(), 3.0 + 3.0 * k, 0.15) << "node " << k;
    if (k == 4) {
      // x = 15 m is the pillar: the node moves to the middle of the gap beside it, between
      // the pillar's edge (y = 1.7 m, grown by the robot's 0.25 m) and the wall's (2.9 m less
      // 0.25 m): y = 2.3 m, or its mirror 0.7 m.
      EXPECT_NEAR(std::abs(p.y() - 1.5), 0.8, 0.1);
    } else {
      EXPECT_NEAR(p.y(), 1.5, 0.1) << "node " << k;
    }
  }
  // Nearly collinear nodes: the Delaunay graph joins each to the next along the corridor.
  EXPECT_TRUE(s.graph->IsConnected());
  for (int k = 0; k + 1 < 9; ++k) {
    bool joined = false;
    for (const GraphEdge& e : s.graph->edges) joined |= (e.a == k && e.b == k + 1);
    EXPECT_TRUE(joined) << k << " - " << k + 1;
  }
}

TEST(CorridorNodes, NoPathOrNoClearPointIsAnErrorNamingIt) {
  try {
    LoadScenario(Write(CorridorDir(true), CorridorScenario(9)));
    FAIL() << "a corridor with a wall across it was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("corridor_nodes: no path from 'from' to 'to'"));
  }
  // 3 m between the walls' inner faces less 2 x 0.1 m of wall: 1.4 m on either side of the
  // line at most, less the robot's 0.25 m: no point has 1.3 m of clearance.
  std::string text = CorridorScenario(9);
  const std::string from = "min_clearance: 0.2, max_offset: 1.2";
  text.replace(text.find(from), from.size(), "min_clearance: 1.3, max_offset: 1.2");
  try {
    LoadScenario(Write(CorridorDir(false), text));
    FAIL() << "a clearance wider than the corridor was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("node 0 at ("));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("has no point with clearance 1.3 m within 1.2 m"));
  }
}

// The search's radius and steps come from the file: both capped.
TEST(CorridorNodes, AnOffsetOrClearancePastTheCapIsRefused) {
  for (const auto& [key, message] :
       {std::pair<std::string, std::string>{"max_offset", "max_offset must be in [0, 10] m"},
        {"min_clearance", "min_clearance must be in [0, 10] m"}}) {
    std::string text = CorridorScenario(9);
    const std::size_t at = text.find(key + ": ");
    ASSERT_NE(at, std::string::npos) << key;
    const std::size_t value = at + key.size() + 2;
    text.replace(value, text.find_first_of(",}", value) - value, "1e9");
    try {
      LoadScenario(Write(CorridorDir(false), text));
      FAIL() << key << " 1e9 was accepted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(message));
    }
  }
}

TEST(CorridorNodes, ExactlyOneWayOfGivingTheNodes) {
  const fs::path dir = CorridorDir(false);
  try {
    LoadScenario(Write(dir, CorridorScenario(5, "  nodes: [[3, 1.5], [6, 1.5]]\n")));
    FAIL() << "both nodes and corridor_nodes were accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(
                              "give exactly one of 'nodes', 'random_nodes' and 'corridor_nodes'"));
  }
}

}  // namespace
}  // namespace camnet
