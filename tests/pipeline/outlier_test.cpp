// Outlier detections on the small simulated loop (one seed, against the simulator's truth):
// with 5 % of the mapped cameras' tags given a wrong id or corners displaced by 30 px, both
// back-ends' camera maps stay about as good as on the clean run (the acceptance of issue 17:
// the smoother within 20 %, the EKF within 50 %), because the pose fit drops the bad tag and
// the smoother's corners carry a Huber loss.

#include <gtest/gtest.h>

#include "camnet/eval/metrics.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/sim/scenario_runner.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

struct Rmse {
  double ekf = 0.0;
  double smoother = 0.0;
  int pose_failures = 0;
  int outliers = 0;
};

Rmse Map(const Scenario& scenario) {
  const ScenarioRun run = RunScenario(scenario, 1);
  const MappingOutcome outcome = RunMapping(run.dataset, {}, SessionOptions{}, true);
  const GroundTruth& truth = *run.dataset.groundtruth;
  Rmse r;
  r.ekf = ComputeMapMetrics(truth, outcome.session.ekf.results.estimate, nullptr)
              .camera_position_rmse_m;
  r.smoother = ComputeMapMetrics(truth, outcome.session.smoother->run.results.estimate, nullptr)
                   .camera_position_rmse_m;
  r.pose_failures = outcome.session.prepared.num_pose_failures;
  r.outliers = run.outlier_tags;
  return r;
}

TEST(Outliers, FivePercentOutlierTagsCostLittleCameraAccuracy) {
  const Rmse clean = Map(testing::SmallLoop());
  Scenario faulty = testing::SmallLoop();
  faulty.options.faults.wrong_tag_id_fraction = 0.025;
  faulty.options.faults.corrupted_corner_fraction = 0.025;
  const Rmse with = Map(faulty);
  EXPECT_EQ(clean.outliers, 0);
  EXPECT_GT(with.outliers, 20);
  EXPECT_LT(with.smoother, 1.2 * clean.smoother) << "clean " << clean.smoother;
  EXPECT_LT(with.ekf, 1.5 * clean.ekf) << "clean " << clean.ekf;
  // Most images with an outlier keep their measurement (the bad tag is dropped).
  EXPECT_LT(with.pose_failures, with.outliers / 4) << with.outliers << " outlier tags";
}

}  // namespace
}  // namespace camnet
