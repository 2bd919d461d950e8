// The paper's 15 m experiment as a scenario (config/lab15.yaml, docs/accuracy.md): four cameras
// around a room-sized loop, a path of about 15 m, every camera calibrated, and camera 0 seeing
// the robot again at the end of the loop.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>

#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "test_support.h"

namespace camnet {
namespace {

TEST(Lab15Scenario, FourCamerasAFifteenMetrePathAndALoopClosure) {
  const Scenario scenario = LoadScenario(testing::SourceDir() / "config" / "lab15.yaml");
  ASSERT_EQ(scenario.cameras.size(), 4u);
  for (const WorldCamera& c : scenario.cameras) {
    const double z = c.T_world_cam.translation().z();
    EXPECT_GE(z, 2.0) << "camera " << c.id;
    EXPECT_LE(z, 2.1 + 1e-9) << "camera " << c.id;
  }
  const ScenarioRun run = RunScenario(scenario, 1);
  EXPECT_EQ(run.summary.calibrated_cameras, 4);
  EXPECT_NEAR(run.summary.distance_m, 15.5, 0.3);
  // Camera 0 is calibrated first and sees the robot again after the loop: it has images
  // after every other camera's calibration ended.
  const Dataset& d = run.dataset;
  ASSERT_EQ(d.calibration.size(), 4u);
  std::int64_t last_calibration_end = 0;
  for (const CalibrationSegment& s : d.calibration) {
    last_calibration_end = std::max(last_calibration_end, s.t_end_ns);
  }
  EXPECT_EQ(d.calibration.front().cam, 0);
  int camera0_after_loop = 0;
  for (const ImageObservation& o : *d.detections) {
    if (o.cam == 0 && o.t_ns > last_calibration_end) ++camera0_after_loop;
  }
  EXPECT_GE(camera0_after_loop, 3);
}

}  // namespace
}  // namespace camnet
