// The default office scenario (config/office.yaml, docs/design.md): its geometry,
// its calibration sets, re-observation on later laps, and determinism.

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"
#include "camnet/world/grid_planner.h"
#include "test_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

const Scenario& Office() {
  static const Scenario scenario = LoadScenario(testing::SourceDir() / "config" / "office.yaml");
  return scenario;
}

const ScenarioRun& OfficeRun() {
  static const ScenarioRun run = RunScenario(Office(), Office().seed);
  return run;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OfficeScenario, GeometryFollowsTheDesign) {
  const Scenario& s = Office();
  EXPECT_EQ(s.cameras.size(), 7u);
  EXPECT_EQ(s.laps, 3);
  std::vector<Eigen::Vector2d> lap = {Eigen::Vector2d(s.start.x, s.start.y)};
  lap.insert(lap.end(), s.lap.begin(), s.lap.end());
  EXPECT_NEAR(PolylineLength(lap), 120.0, 0.1);
  EXPECT_NEAR((lap.back() - lap.front()).norm(), 0.0, 1e-9) << "a lap is closed";
  for (const WorldCamera& c : s.cameras) {
    const double z = c.T_world_cam.translation().z();
    EXPECT_GE(z, 2.0) << "camera " << c.id;
    EXPECT_LE(z, 2.5) << "camera " << c.id;
    // Pitched down: the optical axis (camera z in world) points below the horizon.
    EXPECT_LT(c.T_world_cam.linear().col(2).z(), -0.3) << "camera " << c.id;
    EXPECT_EQ(c.camera.width, 640);
    EXPECT_EQ(c.camera.height, 480);
    EXPECT_NEAR(c.camera.fx(), 790.0, 15.0);
  }
}

TEST(OfficeScenario, TargetPassesOneAndAHalfToTwoAndAHalfMetresFromEveryLens) {
  const Scenario& s = Office();
  const TargetModel target = LoadTarget(s.target_config);
  const auto [lo, hi] = target.ExtentInRobot();
  const double centre_height = (lo.z() + hi.z()) / 2;
  std::vector<Pose2> poses;
  Pose2 pose = s.start;
  for (const Pose2& step : StepsThroughWaypoints(s.start, s.lap, s.options.motion.step_length_m)) {
    pose = Compose(pose, step);
    poses.push_back(pose);
  }
  for (const WorldCamera& c : s.cameras) {
    const int station = CalibrationStation(c, poses, centre_height);
    ASSERT_GE(station, 0) << "camera " << c.id;
    const Eigen::Vector3d centre(poses[station].x, poses[station].y, centre_height);
    const double range = (c.T_world_cam.translation() - centre).norm();
    EXPECT_GE(range, 1.5) << "camera " << c.id;
    EXPECT_LE(range, 2.5) << "camera " << c.id;
  }
}

TEST(OfficeScenario, EveryCameraGetsThirtyTwoPanelCalibrationImages) {
  const Scenario& s = Office();
  const ScenarioRun& run = OfficeRun();
  const TargetModel target = LoadTarget(s.target_config);
  ASSERT_EQ(run.dataset.calibration.size(), s.cameras.size());
  for (const CalibrationSegment& seg : run.dataset.calibration) {
    EXPECT_EQ(seg.manoeuvre, "rotation");
    int images = 0;
    for (const ImageObservation& o : *run.dataset.detections) {
      if (o.cam != seg.cam || o.t_ns < seg.t_begin_ns || o.t_ns > seg.t_end_ns) continue;
      ++images;
      std::map<int, int> tags_per_panel;
      for (const TagObservation& t : o.tags) ++tags_per_panel[target.FindTag(t.tag_id)->panel];
      int panels = 0;
      for (const auto& [panel, n] : tags_per_panel) panels += n >= 4 ? 1 : 0;
      EXPECT_GE(panels, 2) << "camera " << seg.cam << " image at " << o.t_ns;
    }
    EXPECT_GE(images, 30) << "camera " << seg.cam;
    // All calibrations happen on the first lap.
    EXPECT_LT(seg.t_end_ns, run.lap_end_ns.at(0));
  }
}

TEST(OfficeScenario, EveryCameraIsReobservedOnLaterLaps) {
  const ScenarioRun& run = OfficeRun();
  ASSERT_EQ(run.lap_end_ns.size(), 3u);
  for (const WorldCamera& c : Office().cameras) {
    for (int lap = 1; lap < 3; ++lap) {
      int images = 0;
      for (const ImageObservation& o : *run.dataset.detections) {
        if (o.cam == c.id && o.t_ns > run.lap_end_ns[lap - 1] && o.t_ns <= run.lap_end_ns[lap]) {
          ++images;
        }
      }
      EXPECT_GE(images, 3) << "camera " << c.id << " on lap " << lap + 1;
    }
  }
}

TEST(OfficeScenario, RunSummaryIsConsistent) {
  const ScenarioRun& run = OfficeRun();
  // Rotation-only manoeuvres drive no distance: the three laps are the total.
  EXPECT_NEAR(run.summary.distance_m, 360.0, 0.5);
  EXPECT_EQ(run.summary.cameras, 7);
  EXPECT_EQ(run.summary.calibrated_cameras, 7);
  EXPECT_EQ(run.summary.images, static_cast<int>(run.images.size()));
  int tags = 0;
  for (const ImageObservation& o : *run.dataset.detections) tags += static_cast<int>(o.tags.size());
  EXPECT_EQ(run.summary.detections, tags);
  // Every image time has an odometry record with the same time stamp.
  std::set<std::int64_t> odometry_times;
  for (const OdometryRecord& r : run.dataset.odometry) odometry_times.insert(r.t_ns);
  for (const ObservationRequest& r : run.images) EXPECT_EQ(odometry_times.count(r.t_ns), 1u);
}

TEST(OfficeScenario, SameSeedGivesTheSameBytes) {
  const fs::path base = fs::temp_directory_path() / ("camnet_office_" + std::to_string(getpid()));
  fs::remove_all(base);
  const ScenarioRun again = RunScenario(Office(), Office().seed);
  WriteDataset(base / "a", OfficeRun().dataset);
  WriteDataset(base / "b", again.dataset);
  for (const char* file : {"dataset.yaml", "odometry.csv", "detections.csv",
                           "groundtruth/robot.csv", "groundtruth/cameras.yaml"}) {
    EXPECT_EQ(ReadText(base / "a" / file), ReadText(base / "b" / file)) << file;
  }
  const ScenarioRun other = RunScenario(Office(), Office().seed + 1);
  WriteDataset(base / "c", other.dataset);
  EXPECT_NE(ReadText(base / "a" / "odometry.csv"), ReadText(base / "c" / "odometry.csv"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace camnet
