// The smoother's alternative starts (SmoothingOptions::alternative_starts) on runs of the
// office scenario where the default start alone stalls in a wrong basin: with the filter's map
// and its chordal re-initialization as further starts, RunSmoothing reaches the optimum that a
// solve started at the simulator's ground truth reaches.

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "camnet/eval/metrics.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/smoothing.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

const SmootherStart& Start(const SmoothingRun& run, const std::string& name) {
  for (const SmootherStart& start : run.starts) {
    if (start.name == name) return start;
  }
  throw std::runtime_error("no start named " + name);
}

struct StartCase {
  double odometry_noise_scale;
  std::uint64_t seed;
  // The starts that stall on this run (cost > 1.1x the optimum): the case's premise.
  std::vector<std::string> stalled;
};

void PrintTo(const StartCase& c, std::ostream* os) {
  *os << c.odometry_noise_scale << "x odometry noise, seed " << c.seed;
}

class SmoothingStarts : public ::testing::TestWithParam<StartCase> {};

TEST_P(SmoothingStarts, ReachTheOptimumOfAStartAtTheTruth) {
  // Runs of the office scenario (fast simulator) found by `camnet experiment compare`, where
  // the default start alone ended far from the optimum.
  const StartCase& param = GetParam();
  Scenario scenario = LoadScenario(testing::SourceDir() / "config" / "office.yaml");
  scenario.options.odometry_noise =
      scenario.options.odometry_noise.Scaled(param.odometry_noise_scale);
  const Dataset dataset = RunScenario(scenario, param.seed).dataset;
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun prepared = pipeline.Prepare(dataset, {}, target);
  std::unique_ptr<Estimator> ekf = MakeEstimator(Backend::kEkf, dataset, BackendOptions{});
  const MappingRun filtered = pipeline.Filter(dataset, prepared, *ekf, "ekf");

  // Alternative starts on (the default), over the smoother's relocalized start: the one these
  // runs were found with (the smoother's own default start is chordal now, checked below).
  SmoothingOptions options;
  options.smoother.chordal_start = false;
  const SmoothingRun run =
      RunSmoothing(pipeline, dataset, prepared, target, options, &filtered.results.estimate);
  // The reference: the same problem started at the ground truth.
  const SmootherStart from_truth = SolveFromStart(pipeline, dataset, prepared, target, options,
                                                  MapEstimateFromTruth(*dataset.groundtruth));
  ASSERT_TRUE(from_truth.usable) << from_truth.message;

  ASSERT_EQ(run.starts.size(), 3u);
  ASSERT_TRUE(run.summary.usable) << run.summary.message;
  for (const std::string& name : param.stalled) {
    EXPECT_GT(Start(run, name).final_cost, 1.1 * from_truth.final_cost)
        << "the " << name << " start no longer stalls on this run: the case needs another seed";
  }
  EXPECT_NEAR(run.summary.final_cost, from_truth.final_cost, 1e-4 * from_truth.final_cost)
      << "chosen start: " << run.chosen_start;
  // The smoother's default start (SmootherOptions::chordal_start) alone reaches it too.
  SmoothingOptions single;
  single.alternative_starts = false;
  const SmoothingRun chordal = RunSmoothing(pipeline, dataset, prepared, target, single, nullptr);
  ASSERT_TRUE(chordal.summary.usable) << chordal.summary.message;
  EXPECT_NEAR(chordal.summary.final_cost, from_truth.final_cost, 1e-4 * from_truth.final_cost);

  // And it is a good map: within its own covariance, better than the filter's trajectory.
  const MapMetrics smoothed =
      ComputeMapMetrics(*dataset.groundtruth, run.run.results.estimate, &dataset.odometry);
  const MapMetrics filter =
      ComputeMapMetrics(*dataset.groundtruth, filtered.results.estimate, &dataset.odometry);
  double nees = 0.0;
  for (const CameraMetrics& c : smoothed.cameras) nees += c.nees / smoothed.cameras.size();
  EXPECT_LT(nees, 12.0);
  EXPECT_LT(smoothed.robot.ate_rmse_m, 0.5 * filter.robot.ate_rmse_m);
  // Also once the turn of the whole map about the start (the same for both) is taken out.
  EXPECT_LT(smoothed.robot.ate_aligned_rmse_m, 0.5 * filter.robot.ate_aligned_rmse_m);
}

INSTANTIATE_TEST_SUITE_P(
    Office, SmoothingStarts,
    ::testing::Values(
        // Default noise, seed 27: the default start stops at camera NEES 352.
        StartCase{1.0, 27, {"default"}},
        // 4x the odometry noise, seed 1: the default and the filter's start both stall (ATE
        // 14 m); only the chordal start finds the optimum (ATE 0.7 m).
        StartCase{4.0, 1, {"default", "filter"}}),
    [](const ::testing::TestParamInfo<StartCase>& info) {
      return "noise" + std::to_string(static_cast<int>(info.param.odometry_noise_scale)) +
             "x_seed" + std::to_string(info.param.seed);
    });

}  // namespace
}  // namespace camnet
