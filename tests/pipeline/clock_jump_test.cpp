// A jump of the odometry's clock on the small simulated loop (one seed, against the simulator's
// truth): forward, the detections after it find no odometry record at their time and are
// dropped and counted, never fused with the wrong robot pose, so the cameras mapped before it
// stay where the clean run puts them; backward, the odometry's times go backwards and the run
// is refused, in memory and on disk.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "camnet/config/config_node.h"
#include "camnet/eval/metrics.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/sim/scenario_runner.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

Scenario WithJump(double jump_s, const ScenarioRun& clean) {
  Scenario scenario = testing::SmallLoop();
  const double t_s = static_cast<double>(clean.lap_end_ns.at(0) - kSimulationStartNs) * 1e-9;
  scenario.options.faults.clock_jumps = {{t_s, jump_s}};
  return scenario;
}

TEST(ClockJump, AForwardJumpDropsTheDetectionsAfterItAndKeepsTheMapBeforeIt) {
  const ScenarioRun clean = RunScenario(testing::SmallLoop(), 1);
  const ScenarioRun jumped = RunScenario(WithJump(5.0, clean), 1);
  const MappingOutcome clean_map = RunMapping(clean.dataset, {}, SessionOptions{}, false);
  const MappingOutcome outcome = RunMapping(jumped.dataset, {}, SessionOptions{}, false);
  int after = 0;
  for (const ImageObservation& o : *jumped.dataset.detections) {
    after += o.t_ns > clean.lap_end_ns.at(0) ? 1 : 0;
  }
  ASSERT_GT(after, 0);
  EXPECT_EQ(clean_map.session.ekf.statistics.num_dropped_for_gap, 0);
  EXPECT_GE(outcome.session.ekf.statistics.num_dropped_for_gap, after * 9 / 10);
  // Nothing after the jump was fused: the map is the one of the first lap, near the truth.
  const MapMetrics m =
      ComputeMapMetrics(*jumped.dataset.groundtruth, outcome.session.ekf.results.estimate, nullptr);
  EXPECT_EQ(m.cameras.size(), 3u);
  EXPECT_LT(m.camera_position_rmse_m, 0.2);
}

TEST(ClockJump, ABackwardJumpIsRefused) {
  const ScenarioRun clean = RunScenario(testing::SmallLoop(), 1);
  const ScenarioRun jumped = RunScenario(WithJump(-5.0, clean), 1);
  EXPECT_THROW(RunMapping(jumped.dataset, {}, SessionOptions{}, false), std::invalid_argument);
  const auto dir = std::filesystem::temp_directory_path() / "camnet_clock_jump_back";
  std::filesystem::remove_all(dir);
  try {
    WriteDataset(dir, jumped.dataset);
    ReadDataset(dir);
    ADD_FAILURE() << "a dataset whose odometry goes back in time was written and read";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("odometry"));
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is not after the previous row's"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camnet
