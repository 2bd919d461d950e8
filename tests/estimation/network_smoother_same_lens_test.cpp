// One physical camera under two identities (NetworkSmoother::SetSameLens, what the pipeline's
// per-pass moved-camera test does): camera 0's second lap is fed as camera 100 with camera 0's
// lens. Against the scene's truth and against the same run with two lenses: one intrinsics
// block for both identities, no less certain than either lens alone, and the two poses of the
// unmoved camera agree within their uncertainty.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/geometry/pose3.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::MakeScene;
using smoother_testing::MeasurementOf;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

constexpr int kSecondIdentity = 100;

// Feeds the scene with camera 0's images after half the run as camera kSecondIdentity.
void FeedSplit(const Scene& scene, NetworkSmoother& smoother, bool same_lens) {
  if (same_lens) smoother.SetSameLens(kSecondIdentity, 0);
  const std::int64_t half = scene.steps[scene.steps.size() / 2].t_ns;
  for (const auto& step : scene.steps) {
    smoother.Propagate(step.t_ns, step.increment, step.increment_covariance);
    for (const ImageObservation& image : step.images) {
      const auto z = MeasurementOf(scene, image);
      if (!z) continue;
      // The image and its measurement both carry the identity.
      ImageObservation relabelled = image;
      Observation observation{*z, &image};
      if (image.cam == 0 && step.t_ns >= half) {
        relabelled.cam = kSecondIdentity;
        observation.measurement.cam = kSecondIdentity;
        observation.image = &relabelled;
      }
      const int cam = observation.measurement.cam;
      if (smoother.HasCamera(cam)) {
        smoother.Observe(observation);
      } else {
        smoother.AddCamera(observation, &scene.cameras.at(image.cam).calibrated);
      }
    }
  }
}

TEST(NetworkSmootherSameLens, TwoIdentitiesShareOneIntrinsicsBlock) {
  SceneOptions scene_options;
  scene_options.laps = 2;
  const Scene scene = MakeScene(scene_options);
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFree;
  NetworkSmoother shared(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedSplit(scene, shared, true);
  ASSERT_TRUE(shared.HasCamera(kSecondIdentity));
  ASSERT_TRUE(shared.Solve().usable);
  NetworkSmoother own(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedSplit(scene, own, false);
  ASSERT_TRUE(own.Solve().usable);

  EXPECT_EQ(shared.Intrinsics(kSecondIdentity).params, shared.Intrinsics(0).params);
  EXPECT_EQ(shared.IntrinsicsCovarianceOf(kSecondIdentity), shared.IntrinsicsCovarianceOf(0));
  EXPECT_NE(own.Intrinsics(kSecondIdentity).params, own.Intrinsics(0).params);
  // Both identities' images inform one block: no entry less certain than with either lens.
  const IntrinsicsCovariance P = shared.IntrinsicsCovarianceOf(0);
  for (int k = 0; k < kNumIntrinsics; ++k) {
    if (P(k, k) == 0.0) continue;
    EXPECT_LE(P(k, k), own.IntrinsicsCovarianceOf(0)(k, k) * (1.0 + 1e-9)) << "entry " << k;
    EXPECT_LE(P(k, k), own.IntrinsicsCovarianceOf(kSecondIdentity)(k, k) * (1.0 + 1e-9))
        << "entry " << k;
  }
  // The camera did not move: both poses are its true pose, within their uncertainty.
  const Eigen::MatrixXd joint = shared.CamerasCovariance({0, kSecondIdentity});
  const Mat6 C = joint.block<6, 6>(0, 0) + joint.block<6, 6>(6, 6) - joint.block<6, 6>(0, 6) -
                 joint.block<6, 6>(6, 0);
  const Vec6 d = BoxMinus(shared.CameraPose(kSecondIdentity), shared.CameraPose(0));
  EXPECT_LT(d.dot(C.ldlt().solve(d)), 22.46);  // chi-square(6) at 0.999
  const Vec6 e = BoxMinus(shared.CameraPose(0), scene.cameras[0].T_world_cam);
  EXPECT_LT(e.head<3>().norm(), 0.1);
}

TEST(NetworkSmootherSameLens, RefusesWhatCannotShareALens) {
  const Scene scene = MakeScene(SceneOptions{});
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target);
  EXPECT_THROW(smoother.SetSameLens(3, 3), std::invalid_argument);
  // A lens owner that is not mapped when the camera is added.
  smoother.SetSameLens(kSecondIdentity, 0);
  bool refused = false;
  for (const auto& step : scene.steps) {
    smoother.Propagate(step.t_ns, step.increment, step.increment_covariance);
    for (const ImageObservation& image : step.images) {
      const auto z = MeasurementOf(scene, image);
      if (!z || refused) continue;
      ImageObservation relabelled = image;
      relabelled.cam = kSecondIdentity;
      Observation observation{*z, &relabelled};
      observation.measurement.cam = kSecondIdentity;
      try {
        smoother.AddCamera(observation, &scene.cameras.at(image.cam).calibrated);
        ADD_FAILURE() << "a camera whose lens owner is not mapped was added";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("which is not mapped"), std::string::npos) << e.what();
      }
      EXPECT_FALSE(smoother.HasCamera(kSecondIdentity));
      observation.image = &image;
      observation.measurement.cam = image.cam;
      smoother.AddCamera(observation, &scene.cameras.at(image.cam).calibrated);
      EXPECT_THROW(smoother.SetSameLens(image.cam, kSecondIdentity), std::invalid_argument);
      refused = true;
    }
    if (refused) break;
  }
  EXPECT_TRUE(refused);
}

}  // namespace
}  // namespace camnet
