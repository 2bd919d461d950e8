// The EKF's linearity probe (EkfLinearityProbe) against what it must be independently of its
// code: with truth Jacobians and no gate the filter's P is exactly the covariance of the
// linear shadow (Monte Carlo NEES in its chi-square band); the shadow agrees with the actual
// error to second order and each update's unexplained part d is second order (both checked by
// how they scale with the noise); the probe changes nothing in the filter.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/geometry/pose3.h"
#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

using ekf_testing::CameraLookingAt;
using ekf_testing::Chi2Quantile;
using ekf_testing::MapTruth;
using ekf_testing::RandomCovariance;

// A run past two cameras, the second met after a turn and a stretch without measurements, then
// a return to the first (a revisit). The noises are scale times draws from Q0, C0, so runs at
// two scales with one seed see the same noise up to that factor.
struct ProbeRun {
  std::shared_ptr<MapTruth> truth = std::make_shared<MapTruth>();
  std::vector<Pose2> increments;
  Mat3 Q0;
  Mat6 C0;
  double scale = 1.0;
};

ProbeRun MakeRun(double scale) {
  ProbeRun run;
  std::mt19937_64 rng(2024);
  run.truth->cameras[0] = FromXyzRpy(CameraLookingAt(Vec3(1.0, 2.0, 2.1), Vec3(1.0, 0.0, 0.5)));
  run.truth->cameras[1] = FromXyzRpy(CameraLookingAt(Vec3(4.0, 5.0, 2.2), Vec3(3.0, 3.0, 0.5)));
  run.C0 = RandomCovariance<6>(rng, 0.005, 0.02);
  run.Q0 = RandomCovariance<3>(rng, 0.005, 0.02);
  run.scale = scale;
  Pose2 pose{0.0, 0.0, 0.0};
  run.truth->robot[0] = pose;
  for (int k = 1; k <= 60; ++k) {
    // East, a left turn north, then a U-turn and back past camera 0.
    const double turn = (k == 20) ? 1.5 : (k == 35 || k == 36) ? 1.5 : 0.0;
    const Pose2 step{0.15, 0.0, turn};
    pose = Compose(pose, step);
    run.truth->robot[k] = pose;
    run.increments.push_back(step);
  }
  return run;
}

// Camera 0 placed at step 3 and measured until step 8, camera 1 placed at 28 and measured to
// 33, camera 0 again from 50 on.
void Feed(const ProbeRun& run, std::uint64_t seed, Ekf* ekf) {
  std::mt19937_64 rng(seed);
  const double s2 = run.scale * run.scale;
  for (int k = 1; k <= 60; ++k) {
    const Vec3 n = run.scale * ekf_testing::SampleGaussian<3>(run.Q0, rng);
    const Pose2& u = run.increments[k - 1];
    ekf->Propagate(k, Pose2{u.x + n[0], u.y + n[1], u.theta + n[2]}, s2 * run.Q0);
    const int cam = (k >= 3 && k <= 8) || k >= 50 ? 0 : (k >= 28 && k <= 33) ? 1 : -1;
    if (cam < 0) continue;
    RelativePoseMeasurement z;
    z.cam = cam;
    z.T_cam_robot = BoxPlus(Inverse(run.truth->cameras.at(cam)) * Lift(run.truth->robot.at(k)),
                            Vec6(run.scale * ekf_testing::SampleGaussian<6>(run.C0, rng)));
    z.covariance = s2 * run.C0;
    z.t_ns = k;
    if (ekf->HasCamera(cam)) {
      ekf->Update(z);
    } else {
      ekf->AugmentCamera(z);
    }
  }
}

EkfOptions IdealUngated() {
  EkfOptions options;
  options.truth_jacobians = true;
  options.gate_chi2 = std::numeric_limits<double>::infinity();
  return options;
}

TEST(EkfLinearityProbeTest, ChangesNothingInTheFilter) {
  const ProbeRun run = MakeRun(1.0);
  Ekf a(run.truth->robot.at(0), Mat3::Zero(), 0, IdealUngated());
  Ekf b(run.truth->robot.at(0), Mat3::Zero(), 0, IdealUngated());
  a.SetTruth(run.truth);
  b.SetTruth(run.truth);
  b.EnableLinearityProbe();
  Feed(run, 5, &a);
  Feed(run, 5, &b);
  EXPECT_EQ(a.State().Covariance(), b.State().Covariance());
  EXPECT_EQ(a.CameraPose(1).matrix(), b.CameraPose(1).matrix());
  // Camera 0 at steps 4-8 and 50-60, camera 1 at 29-33 (steps 3 and 28 place them).
  const EkfLinearityReport report = b.LinearityReport();
  ASSERT_EQ(report.updates.size(), 21u);
  EXPECT_EQ(report.updates[0].pass, 0);
  EXPECT_TRUE(report.updates[10].first_of_pass);
  EXPECT_EQ(report.updates[10].cam, 0);
  EXPECT_EQ(report.updates[10].pass, 1);
}

TEST(EkfLinearityProbeTest, TheShadowIsConsistentWithTheIdealFiltersCovariance) {
  // Truth Jacobians and no gate: the gains do not depend on the noise, P evolves
  // deterministically, and the shadow is a linear function of the Gaussian noises whose
  // covariance is P if the probe follows the filter's recursion exactly.
  const ProbeRun run = MakeRun(3.0);
  constexpr int kSeeds = 400;
  double robot = 0.0, camera0 = 0.0, camera1 = 0.0, actual = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Ekf ekf(run.truth->robot.at(0), Mat3::Zero(), 0, IdealUngated());
    ekf.SetTruth(run.truth);
    ekf.EnableLinearityProbe();
    Feed(run, 1000 + seed, &ekf);
    const EkfLinearityReport report = ekf.LinearityReport();
    robot += report.robot.shadow_nees / kSeeds;
    camera0 += report.cameras.at(0).shadow_nees / kSeeds;
    camera1 += report.cameras.at(1).shadow_nees / kSeeds;
    actual += report.cameras.at(1).nees / kSeeds;
  }
  // 99 % bands of the average of kSeeds chi-square draws.
  const auto lo = [](int dof) { return Chi2Quantile(0.005, kSeeds * dof) / kSeeds; };
  const auto hi = [](int dof) { return Chi2Quantile(0.995, kSeeds * dof) / kSeeds; };
  EXPECT_GT(robot, lo(3));
  EXPECT_LT(robot, hi(3));
  EXPECT_GT(camera0, lo(6));
  EXPECT_LT(camera0, hi(6));
  EXPECT_GT(camera1, lo(6));
  EXPECT_LT(camera1, hi(6));
  // At this noise (heading sigma ~0.1 rad) the actual error is not that linear system's.
  EXPECT_GT(actual, hi(6)) << "the run is not nonlinear enough to test anything";
}

TEST(EkfLinearityProbeTest, WhatTheLinearModelLeavesOutIsSecondOrder) {
  // Same noise draws at noise scales s and s/2: e and e_s are first order in s, their
  // difference and each update's d second order, so |e - e_s| and |d| (hence d^T S^-1 d / s^0
  // with S ~ s^2: d^T S^-1 d ~ s^2) fall by 4 when s halves.
  double difference[2], nonlinear[2], error[2];
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? 0.2 : 0.1;
    const ProbeRun run = MakeRun(s);
    Ekf ekf(run.truth->robot.at(0), Mat3::Zero(), 0, IdealUngated());
    ekf.SetTruth(run.truth);
    ekf.EnableLinearityProbe();
    Feed(run, 77, &ekf);
    const Eigen::VectorXd e = ekf.LinearityProbe()->ActualError(ekf.State());
    const Eigen::VectorXd e_s = ekf.LinearityProbe()->ShadowError(ekf.State());
    difference[i] = (e - e_s).norm();
    error[i] = e.norm();
    nonlinear[i] = 0.0;
    for (const EkfUpdateLinearity& u : ekf.LinearityReport().updates) {
      nonlinear[i] += std::sqrt(u.nonlinear_chi2);
    }
  }
  EXPECT_NEAR(error[0] / error[1], 2.0, 0.1);
  EXPECT_NEAR(difference[0] / difference[1], 4.0, 0.4);
  // sqrt(d^T S^-1 d) ~ |d| / s ~ s.
  EXPECT_NEAR(nonlinear[0] / nonlinear[1], 2.0, 0.2);
  EXPECT_LT(difference[1], 0.05 * error[1]);
}

TEST(EkfLinearityProbeTest, TheThreeNonlinearPartsSumToTheErrorLessItsShadow) {
  const ProbeRun run = MakeRun(3.0);
  Ekf ekf(run.truth->robot.at(0), Mat3::Zero(), 0, IdealUngated());
  ekf.SetTruth(run.truth);
  ekf.EnableLinearityProbe();
  Feed(run, 11, &ekf);
  const EkfLinearityProbe& probe = *ekf.LinearityProbe();
  using Source = EkfLinearityProbe::Source;
  const Eigen::VectorXd difference =
      probe.ActualError(ekf.State()) - probe.ShadowError(ekf.State());
  const Eigen::VectorXd sum = probe.NonlinearPart(ekf.State(), Source::kPropagation) +
                              probe.NonlinearPart(ekf.State(), Source::kPlacement) +
                              probe.NonlinearPart(ekf.State(), Source::kUpdate);
  ASSERT_GT(difference.norm(), 1e-3);
  EXPECT_LT((sum - difference).norm(), 1e-9 * difference.norm());
  // Every source contributes at this noise.
  for (Source s : {Source::kPropagation, Source::kPlacement, Source::kUpdate}) {
    EXPECT_GT(probe.NonlinearPart(ekf.State(), s).norm(), 1e-6);
  }
}

TEST(EkfLinearityProbeTest, NeedsATruthAndAnEmptyMap) {
  Ekf ekf(Pose2{}, Mat3::Zero(), 0);
  EXPECT_THROW(ekf.EnableLinearityProbe(), std::invalid_argument);
  EXPECT_THROW(ekf.LinearityReport(), std::logic_error);
}

}  // namespace
}  // namespace camnet
