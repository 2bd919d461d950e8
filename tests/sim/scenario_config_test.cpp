// Scenario YAML: every key checked with file:line:col errors, and the three
// world types (waypoints, random graph, floor plan) load and run.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>

#include "camnet/config/config_node.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using ::testing::MatchesRegex;

fs::path WriteScenario(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("camnet_scenario_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << text;
  return file;
}

std::string Target() { return (testing::SourceDir() / "config" / "target_paper.yaml").string(); }

// A minimal valid waypoints scenario; `extra` is appended at the top level.
std::string Minimal(const std::string& extra = "") {
  return "name: corridor\n"
         "target: " +
         Target() +
         "\n"
         "world: {type: waypoints}\n"
         "cameras:\n"
         "  - {id: 0, position: [5.0, 1.5, 2.1], look_at: [5.0, 0.0, 0.49]}\n"
         "start: [0, 0, 0]\n"
         "route: {laps: 2, waypoints: [[10, 0], [0, 0]]}\n" +
         extra;
}

std::string ErrorOf(const std::string& name, const std::string& text) {
  try {
    LoadScenario(WriteScenario(name, text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioConfig, MinimalScenarioLoadsWithDefaults) {
  const Scenario s = LoadScenario(WriteScenario("minimal", Minimal()));
  EXPECT_EQ(s.name, "corridor");
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].camera.width, 640);
  EXPECT_EQ(s.laps, 2);
  EXPECT_EQ(s.options.calibration_path, LocalPath::kRotationOnly);
  EXPECT_EQ(s.options.calibration.num_images, 30);
  EXPECT_DOUBLE_EQ(s.options.observation.pixel_sigma, 0.3);
  EXPECT_DOUBLE_EQ(s.options.observation.visibility.max_view_angle_deg, 70.0);
  EXPECT_FALSE(s.floor_plan);
}

TEST(ScenarioConfig, ErrorsNameTheFileLineAndKey) {
  EXPECT_THAT(ErrorOf("typo", Minimal("pixel_sigma: 0.5\n")),
              MatchesRegex(".*typo\\.yaml:8:1: .*unknown key 'pixel_sigma'.*"));
  EXPECT_THAT(ErrorOf("manoeuvre", Minimal("calibration: {manoeuvre: spiral}\n")),
              MatchesRegex(".*manoeuvre\\.yaml:8:26: .*unknown local path 'spiral'.*"));
  EXPECT_THAT(ErrorOf("noise", Minimal("odometry_noise: {k_d: -1}\n")),
              MatchesRegex(".*noise\\.yaml:8:17: .*k_d must be finite and >= 0.*"));
  EXPECT_THAT(ErrorOf("angle", Minimal("observation: {max_view_angle_deg: 95}\n")),
              MatchesRegex(".*angle\\.yaml:8:14: .*max_view_angle_deg.*"));
  EXPECT_THAT(ErrorOf("world", "name: x\ntarget: " + Target() + "\nworld: {type: maze}\n"),
              MatchesRegex(".*world\\.yaml:3:15: .*unknown world type 'maze'.*"));
  std::string duplicate = Minimal();
  duplicate.insert(duplicate.find("start:"),
                   "  - {id: 0, position: [1.0, 1.5, 2.1], look_at: [1.0, 0.0, 0.49]}\n");
  EXPECT_THAT(ErrorOf("duplicate", duplicate),
              MatchesRegex(".*duplicate\\.yaml:6:10: .*duplicate camera id 0.*"));
  std::string missing_target = Minimal();
  missing_target.replace(missing_target.find(Target()), Target().size(), "no_such_target.yaml");
  EXPECT_THAT(ErrorOf("missing_target", missing_target),
              MatchesRegex(".*missing_target\\.yaml:2:9: .*does not exist.*"));
  EXPECT_THAT(
      ErrorOf("bad_lens", Minimal("camera_defaults: {intrinsics: [-790, 790, 320, 240]}\n")),
      MatchesRegex(".*bad_lens\\.yaml:8:18: .*fx.*"));
  std::string vertical = Minimal();
  vertical.replace(vertical.find("look_at: [5.0, 0.0, 0.49]"), 25, "look_at: [5.0, 1.5, 0.49]");
  EXPECT_THAT(ErrorOf("vertical", vertical), MatchesRegex(".*vertical\\.yaml:5:5: .*vertical.*"));
}

TEST(ScenarioConfig, RandomGraphWorldRunsAndCalibratesEveryCamera) {
  const std::string text =
      "name: graph\n"
      "target: " +
      Target() +
      "\n"
      "world: {type: random_graph, graph: delaunay, nodes: 6, extent: [20, 15],"
      " min_spacing: 5, seed: 4}\n"
      "route: {laps: 1, visit: all}\n"
      "calibration: {images: 20}\n";
  const Scenario s = LoadScenario(WriteScenario("graph", text));
  ASSERT_TRUE(s.graph.has_value());
  EXPECT_EQ(s.graph->nodes.size(), 6u);
  EXPECT_TRUE(s.graph->IsConnected());
  ASSERT_EQ(s.cameras.size(), 6u);
  for (const WorldCamera& c : s.cameras) {
    const double height = c.T_world_cam.translation().z();
    EXPECT_GE(height, 2.0);
    EXPECT_LE(height, 2.5);
    const Eigen::Vector2d foot = c.T_world_cam.translation().head<2>();
    EXPECT_NEAR((foot - s.graph->nodes[c.id]).norm(), 1.55, 0.151);
  }
  // The lap starts and ends at node 0 and passes every node.
  EXPECT_NEAR((s.lap.back() - s.graph->nodes[0]).norm(), 0.0, 1e-9);
  const ScenarioRun run = RunScenario(s, 1);
  EXPECT_EQ(run.summary.calibrated_cameras, 6);
  for (const CalibrationSegment& seg : run.dataset.calibration) {
    int images = 0;
    for (const ObservationRequest& r : run.images) {
      images += (r.cam == seg.cam && r.t_ns >= seg.t_begin_ns && r.t_ns <= seg.t_end_ns) ? 1 : 0;
    }
    EXPECT_EQ(images, 20) << "camera " << seg.cam;
  }
  // The world does not depend on the run seed.
  const Scenario again = LoadScenario(WriteScenario("graph", text));
  EXPECT_TRUE(again.cameras[3].T_world_cam.isApprox(s.cameras[3].T_world_cam, 0.0));
}

TEST(ScenarioConfig, FloorPlanWorldKeepsWallsBetweenRooms) {
  const Scenario s =
      LoadScenario(testing::SourceDir() / "datasets" / "small_office" / "scenario.yaml");
  ASSERT_TRUE(s.floor_plan);
  ASSERT_EQ(s.cameras.size(), 6u);
  // Every leg of the route stays in free space of the inflated plan.
  const FloorPlan free_space = s.floor_plan->Inflated(0.25);
  Eigen::Vector2d previous(s.start.x, s.start.y);
  for (const Eigen::Vector2d& p : s.lap) {
    EXPECT_FALSE(free_space.SegmentBlocked(previous, p))
        << previous.transpose() << " -> " << p.transpose();
    previous = p;
  }
  const ScenarioRun run = RunScenario(s, s.seed);
  EXPECT_EQ(run.summary.calibrated_cameras, 6);
  // A camera in the top-left room looking across the wall at x = 6 m sees the
  // target without the walls and nothing with them.
  const TargetModel target = LoadTarget(s.target_config);
  const VisibilityModel with_walls(target, s.options.observation.visibility, s.floor_plan);
  const VisibilityModel without_walls(target, s.options.observation.visibility);
  WorldCamera across;
  across.camera = DefaultWebcam();
  across.T_world_cam = LookAtPose(Eigen::Vector3d(5.4, 6.0, 2.0), Eigen::Vector3d(6.9, 6.0, 0.49));
  const Eigen::Isometry3d robot = Lift(Pose2{6.9, 6.0, 0.0});
  EXPECT_GE(without_walls.Visible(across, robot).size(), 4u);
  EXPECT_TRUE(with_walls.Visible(across, robot).empty());
  int occluded = 0;
  for (const ProjectedTag& t : with_walls.ProjectAll(across, robot)) {
    occluded += t.visibility == TagVisibility::kOccludedByWall ? 1 : 0;
  }
  EXPECT_GE(occluded, 4);
  // And no detection is ever of a tag the walls hide.
  for (const ImageObservation& o : *run.dataset.detections) {
    Pose2 pose;
    for (const StampedPose2& p : run.dataset.groundtruth->robot) {
      if (p.t_ns == o.t_ns) pose = p.pose;
    }
    const auto verdicts = with_walls.ProjectAll(FindCamera(s.cameras, o.cam), Lift(pose));
    for (const TagObservation& t : o.tags) {
      for (const ProjectedTag& v : verdicts) {
        if (v.tag_id == t.tag_id) {
          EXPECT_EQ(v.visibility, TagVisibility::kVisible);
        }
      }
    }
  }
}

}  // namespace
}  // namespace camnet
