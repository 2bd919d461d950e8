// Joint refinement of the cameras' intrinsics: starting from a per-camera calibration (truth
// plus an error drawn from the calibration's covariance), the whole run's corners should bring
// the intrinsics closer to the truth than the calibration alone, and report a covariance that
// is no larger than the prior.

#include <gtest/gtest.h>

#include <cmath>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::FeedScene;
using smoother_testing::MakeScene;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

// Σ_k (e_k / σ_prior,k)² over the entries with a prior: the intrinsics error in units of the
// calibration's own uncertainty, so focal lengths and distortion weigh alike.
double NormalizedError(const IntrinsicsVector& estimate, const IntrinsicsVector& truth,
                       const IntrinsicsCovariance& prior) {
  double sum = 0.0;
  for (int k = 0; k < kNumIntrinsics; ++k) {
    if (prior(k, k) > 0.0) sum += std::pow(estimate[k] - truth[k], 2) / prior(k, k);
  }
  return sum;
}

TEST(NetworkSmootherIntrinsicsTest, JointRefinementBeatsThePerCameraCalibration) {
  double before = 0.0, after = 0.0;
  int cameras = 0;
  for (std::uint64_t seed : {101u, 102u, 103u}) {
    SceneOptions scene_options;
    scene_options.seed = seed;
    scene_options.laps = 3;
    const Scene scene = MakeScene(scene_options);
    SmootherOptions options;
    options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
    NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
    FeedScene(scene, smoother);
    ASSERT_TRUE(smoother.Solve().usable);
    for (const auto& camera : scene.cameras) {
      ASSERT_TRUE(smoother.HasCamera(camera.cam));
      before += NormalizedError(camera.calibrated.params, camera.truth.params,
                                camera.calibration_covariance);
      after += NormalizedError(smoother.Intrinsics(camera.cam).params, camera.truth.params,
                               camera.calibration_covariance);
      // The posterior is the prior plus information: no entry may become less certain.
      const IntrinsicsCovariance posterior = smoother.IntrinsicsCovarianceOf(camera.cam);
      for (int k = 0; k < kNumIntrinsics; ++k) {
        EXPECT_LE(posterior(k, k), camera.calibration_covariance(k, k) * (1.0 + 1e-9));
      }
      // k3 had no prior variance: it stays at the calibrated value.
      EXPECT_EQ(smoother.Intrinsics(camera.cam).params[kIndexK3],
                camera.calibrated.params[kIndexK3]);
      ++cameras;
    }
  }
  // before / cameras is a chi-square with 8 dof per camera in expectation (8).
  RecordProperty("normalized_error_before", std::to_string(before / cameras));
  RecordProperty("normalized_error_after", std::to_string(after / cameras));
  EXPECT_LT(after, 0.5 * before) << "per camera: before " << before / cameras << ", after "
                                 << after / cameras;
}

TEST(NetworkSmootherIntrinsicsTest, FixedIntrinsicsStayPut) {
  const Scene scene = MakeScene(SceneOptions{});
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target);
  FeedScene(scene, smoother);
  ASSERT_TRUE(smoother.Solve().usable);
  for (const auto& camera : scene.cameras) {
    EXPECT_EQ(smoother.Intrinsics(camera.cam).params, camera.calibrated.params);
    EXPECT_TRUE(smoother.IntrinsicsCovarianceOf(camera.cam).isZero(0.0));
  }
}

}  // namespace
}  // namespace camnet
