// The step-by-step simulator: the image policy, the calibration record, and
// the odometry it reports against the ground truth it keeps.

#include "camnet/sim/simulator.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>

#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

TargetModel SimulatorPaperTarget() {
  return LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
}

// One camera on the north side of a straight east-west corridor at y = 0,
// looking at (5, 0).
std::vector<WorldCamera> SimulatorCorridorCamera() {
  WorldCamera c;
  c.id = 2;
  c.camera = DefaultWebcam();
  c.T_world_cam = LookAtPose(Eigen::Vector3d(5.0, 1.5, 2.1), Eigen::Vector3d(5.0, 0.0, 0.49));
  return {c};
}

int ImagesOf(const Simulator& sim, int cam) {
  int n = 0;
  for (const ObservationRequest& r : sim.images()) n += r.cam == cam ? 1 : 0;
  return n;
}

TEST(Simulator, UncalibratedCamerasRecordNothing) {
  Simulator sim(SimulatorCorridorCamera(), SimulatorPaperTarget(), SimulatorOptions{},
                Pose2{0, 0, 0}, 1);
  sim.DriveThrough({{10.0, 0.0}});
  EXPECT_FALSE(sim.IsCalibrated(2));
  EXPECT_TRUE(sim.images().empty());
  EXPECT_NEAR(sim.distance_m(), 10.0, 1e-9);
}

TEST(Simulator, CalibrationThenPassesFollowThePolicy) {
  SimulatorOptions options;
  options.observe.max_per_pass = 5;
  options.observe.every_n_steps = 2;
  Simulator sim(SimulatorCorridorCamera(), SimulatorPaperTarget(), options, Pose2{0, 0, 0}, 1);
  sim.DriveThrough({{5.0, 0.0}});
  const std::int64_t t_begin = sim.time_ns();
  const int taken = sim.Calibrate(2);
  EXPECT_EQ(taken, 30);
  EXPECT_TRUE(sim.IsCalibrated(2));
  EXPECT_EQ(ImagesOf(sim, 2), 30);
  const Dataset during =
      sim.MakeDataset("corridor", testing::SourceDir() / "config" / "target_paper.yaml");
  ASSERT_EQ(during.calibration.size(), 1u);
  EXPECT_EQ(during.calibration[0].t_begin_ns, t_begin);
  EXPECT_EQ(during.calibration[0].manoeuvre, "rotation");
  EXPECT_NEAR(sim.pose().x, 5.0, 1e-9) << "the manoeuvre ends where it began";

  // Drive away east, come back west: two passes, each capped at 5 images.
  sim.DriveThrough({{10.0, 0.0}, {0.0, 0.0}});
  const int after = ImagesOf(sim, 2) - 30;
  EXPECT_GE(after, 6);
  EXPECT_LE(after, 15) << "the rest of the first pass plus two more passes, 5 each at most";

  // Images of a pass are every second odometry record.
  std::map<std::int64_t, std::size_t> record_index;
  for (std::size_t i = 0; i < during.odometry.size(); ++i)
    record_index[during.odometry[i].t_ns] = i;
  const Dataset d =
      sim.MakeDataset("corridor", testing::SourceDir() / "config" / "target_paper.yaml");
  for (std::size_t i = 0; i < d.odometry.size(); ++i) record_index[d.odometry[i].t_ns] = i;
  std::vector<std::size_t> idx;
  for (const ObservationRequest& r : sim.images()) {
    if (r.t_ns > during.calibration[0].t_end_ns) idx.push_back(record_index.at(r.t_ns));
  }
  for (std::size_t k = 1; k < idx.size(); ++k) EXPECT_GE(idx[k] - idx[k - 1], 2u);
}

// The reported increments differ from the true ones (ground truth) as the
// odometry model says. The increment covariance is singular for a straight
// step (no turn, so no lateral noise: rank 2), so the squared Mahalanobis
// distance is taken in the covariance's range and its mean compared with the
// mean rank (the chi-square degrees of freedom).
TEST(Simulator, OdometryErrorsMatchTheModel) {
  Simulator sim(SimulatorCorridorCamera(), SimulatorPaperTarget(), SimulatorOptions{},
                Pose2{0, 0, 0}, 17);
  for (int lap = 0; lap < 20; ++lap) sim.DriveThrough({{4.0, 0.0}, {4.0, 3.0}, {0.0, 0.0}});
  const Dataset d = sim.MakeDataset("loop", testing::SourceDir() / "config" / "target_paper.yaml");
  const OdometryModel model(d.odometry_noise);
  const auto& truth = d.groundtruth->robot;
  ASSERT_EQ(truth.size(), d.odometry.size());
  double chi2 = 0.0;
  int dof = 0;
  int n = 0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const Pose2 true_increment = Between(truth[i - 1].pose, truth[i].pose);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
        model.IncrementCovariance(true_increment));
    const Pose2& m = d.odometry[i].increment;
    const Eigen::Vector3d e(m.x - true_increment.x, m.y - true_increment.y,
                            WrapAngle(m.theta - true_increment.theta));
    const double largest = eig.eigenvalues().maxCoeff();
    for (int k = 0; k < 3; ++k) {
      const double lambda = eig.eigenvalues()[k];
      const double along = eig.eigenvectors().col(k).dot(e);
      if (lambda > 1e-9 * largest) {
        chi2 += along * along / lambda;
        ++dof;
      } else {
        // No variance in this direction: the error has none either.
        EXPECT_LT(std::abs(along), 1e-6) << "step " << i;
      }
    }
    ++n;
  }
  // Standard error of the chi-square sum: sqrt(2 dof), dof ~ 5000 here.
  EXPECT_NEAR(chi2, dof, 4.0 * std::sqrt(2.0 * dof));
  EXPECT_GT(dof, 2 * n) << "mostly rank-2 straight steps plus rank-3 turning steps";
}

TEST(Simulator, SameSeedSameRun) {
  auto run = [](std::uint64_t seed) {
    Simulator sim(SimulatorCorridorCamera(), SimulatorPaperTarget(), SimulatorOptions{},
                  Pose2{0, 0, 0}, seed);
    sim.DriveThrough({{5.0, 0.0}});
    sim.Calibrate(2);
    sim.DriveThrough({{9.0, 0.0}});
    return sim.MakeDataset("x", testing::SourceDir() / "config" / "target_paper.yaml");
  };
  const Dataset a = run(3), b = run(3), c = run(4);
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  for (std::size_t i = 0; i < a.odometry.size(); ++i) {
    EXPECT_EQ(a.odometry[i].increment.x, b.odometry[i].increment.x);
    EXPECT_EQ(a.odometry[i].t_ns, b.odometry[i].t_ns);
  }
  ASSERT_EQ(a.detections->size(), b.detections->size());
  EXPECT_EQ(a.detections->back().tags.back().corners[3],
            b.detections->back().tags.back().corners[3]);
  EXPECT_NE(a.odometry.back().increment.x, c.odometry.back().increment.x);
}

TEST(Simulator, UnknownCameraIsAnError) {
  Simulator sim(SimulatorCorridorCamera(), SimulatorPaperTarget(), SimulatorOptions{}, Pose2{}, 1);
  EXPECT_THROW(sim.Calibrate(7), std::out_of_range);
  EXPECT_THROW(sim.IsCalibrated(7), std::out_of_range);
}

}  // namespace
}  // namespace camnet
