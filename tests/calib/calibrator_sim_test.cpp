// The calibrator on the paper's local paths, simulated by camnet/sim (fast observation path,
// 0.3 px Gaussian noise per corner coordinate, ground truth from the simulator): Rotation-only is
// calibrated within 1 % with the right target poses; One-panel translation is refused as
// degenerate; Stationary is accepted with much larger standard deviations; too few images and
// a too distant target are refused; the reported standard deviations match the actual errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "calib/calib_sim_runs.h"
#include "camnet/calib/camera_calibrator.h"
#include "camnet/calib/pose_estimator.h"
#include "camnet/geometry/so3.h"

namespace camnet {
namespace {

using testing::RunManoeuvre;
using testing::ToCalibrationData;

constexpr double kSigmaPx = 0.3;

double AngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return LogSO3(a.linear() * b.linear().transpose()).norm();
}

TEST(CalibratorSimTest, RotationOnlyRecoversIntrinsicsAndRobotPoses) {
  const TargetModel target = testing::PaperTarget();
  const WorldCamera camera = testing::NearTestCamera();
  const testing::ManoeuvreRun run =
      RunManoeuvre(target, LocalPath::kRotationOnly, camera, 1, kSigmaPx);
  const CalibrationData data = ToCalibrationData(target, run);
  ASSERT_EQ(data.images.size(), 30u);

  const CalibrationResult result = CalibrateCamera(data, CalibrationOptions{});
  ASSERT_TRUE(result.ok()) << result.message;
  const CameraModel& truth = camera.camera;
  for (int i = kIndexFx; i <= kIndexCy; ++i) {
    EXPECT_NEAR(result.camera.params[i], truth.params[i], 0.01 * truth.params[i]) << "param " << i;
    // And consistent with the reported uncertainty.
    EXPECT_LT(std::abs(result.camera.params[i] - truth.params[i]), 4.0 * result.param_std[i]);
  }
  // A fit down to the noise: E|e|^2 = 2 sigma^2 per corner, less the fitted parameters' share.
  const double dof_share = 1.0 - (5.0 + 6.0 * 30) / (2.0 * result.num_points);
  EXPECT_NEAR(result.rms_px, std::sqrt(2.0 * dof_share) * kSigmaPx, 0.02);
  EXPECT_NEAR(result.sigma_px, kSigmaPx, 0.02);

  // T_cam_robot of every image, from the calibration itself and from the pose estimator run
  // afterwards with the calibrated camera, within 1 cm and 0.5 degrees of the truth.
  ASSERT_EQ(result.images.size(), run.observations.size());
  for (const CalibratedImage& image : result.images) {
    const Eigen::Isometry3d& T_true = run.T_cam_robot[image.index];
    EXPECT_LT((image.T_cam_target.translation() - T_true.translation()).norm(), 0.01);
    EXPECT_LT(AngleBetween(image.T_cam_target, T_true), 0.5 * testing::kPi / 180.0);

    const auto z = EstimateTargetPose(result.camera, target, run.observations[image.index], {});
    ASSERT_TRUE(z.has_value()) << "image " << image.index;
    EXPECT_LT((z->T_cam_robot.translation() - T_true.translation()).norm(), 0.01);
    EXPECT_LT(AngleBetween(z->T_cam_robot, T_true), 0.5 * testing::kPi / 180.0);
  }
}

TEST(CalibratorSimTest, OnePanelTranslationIsRefusedAsDegenerate) {
  const TargetModel target = testing::PaperTarget();
  // Ten noise draws per camera: the refusal must not depend on the draw (seed 502 in front of
  // the near camera once got a focal std of 9 %, under the covariance test's 10 %).
  for (const WorldCamera& camera : {testing::TestCamera(), testing::NearTestCamera()}) {
    for (std::uint64_t seed = 500; seed < 510; ++seed) {
      const testing::ManoeuvreRun run =
          RunManoeuvre(target, LocalPath::kOnePanelTranslation, camera, seed, kSigmaPx);
      const CalibrationData data = ToCalibrationData(target, run);
      ASSERT_EQ(data.images.size(), 30u);
      for (const CalibrationImage& image : data.images) ASSERT_EQ(image.patches.size(), 1u);

      const CalibrationResult result = CalibrateCamera(data, CalibrationOptions{});
      EXPECT_EQ(result.status, CalibrationStatus::kRefused) << "seed " << seed;
      EXPECT_NE(result.message.find("degenerate views"), std::string::npos) << result.message;
      EXPECT_LT(result.conditioning.plane_orientation_spread_deg, 1.0) << "seed " << seed;
    }
  }
}

// Keeps the two largest patches of every image: the paper's minimal case (two non-parallel
// panels seen from one pose) even where a near camera sees a third panel.
CalibrationData KeepTwoLargestPatches(CalibrationData data) {
  for (CalibrationImage& image : data.images) {
    std::sort(image.patches.begin(), image.patches.end(),
              [](const PatchView& a, const PatchView& b) { return a.size() > b.size(); });
    if (image.patches.size() > 2) image.patches.resize(2);
  }
  return data;
}

TEST(CalibratorSimTest, StationaryIsAcceptedWithMuchLargerStandardDeviations) {
  const TargetModel target = testing::PaperTarget();
  const WorldCamera camera = testing::NearTestCamera();
  const testing::ManoeuvreRun stationary =
      RunManoeuvre(target, LocalPath::kStationary, camera, 3, kSigmaPx);
  const CalibrationData data = KeepTwoLargestPatches(ToCalibrationData(target, stationary));
  ASSERT_EQ(data.images.size(), 30u);
  for (const CalibrationImage& image : data.images) ASSERT_EQ(image.patches.size(), 2u);
  for (const Eigen::Isometry3d& T : stationary.T_cam_robot) {
    ASSERT_LT((T.translation() - stationary.T_cam_robot[0].translation()).norm(), 1e-12);
    ASSERT_LT(AngleBetween(T, stationary.T_cam_robot[0]), 1e-12);
  }

  const CalibrationResult result = CalibrateCamera(data, CalibrationOptions{});
  ASSERT_TRUE(result.ok()) << result.message;
  // Two panels of the "Y", 40-80 degrees apart.
  EXPECT_GT(result.conditioning.plane_orientation_spread_deg, 30.0);
  const CameraModel& truth = camera.camera;
  for (int i = kIndexFx; i <= kIndexCy; ++i) {
    EXPECT_LT(std::abs(result.camera.params[i] - truth.params[i]), 4.0 * result.param_std[i]);
  }

  const testing::ManoeuvreRun rotation =
      RunManoeuvre(target, LocalPath::kRotationOnly, camera, 3, kSigmaPx);
  const CalibrationResult reference = CalibrateCamera(ToCalibrationData(target, rotation), {});
  ASSERT_TRUE(reference.ok()) << reference.message;
  for (int i = kIndexFx; i <= kIndexCy; ++i) {
    EXPECT_GT(result.param_std[i], 2.0 * reference.param_std[i]) << "param " << i;
  }
}

TEST(CalibratorSimTest, TooFewImagesAreRefused) {
  const TargetModel target = testing::PaperTarget();
  const testing::ManoeuvreRun run =
      RunManoeuvre(target, LocalPath::kStationary, testing::TestCamera(), 4, kSigmaPx);
  CalibrationData data = ToCalibrationData(target, run);
  data.images.resize(1);
  const CalibrationResult result = CalibrateCamera(data, CalibrationOptions{});
  EXPECT_EQ(result.status, CalibrationStatus::kRefused);
  EXPECT_NE(result.message.find("degenerate views"), std::string::npos) << result.message;

  data.images.clear();
  const CalibrationResult none = CalibrateCamera(data, CalibrationOptions{});
  EXPECT_EQ(none.status, CalibrationStatus::kRefused);
  EXPECT_NE(none.message.find("degenerate views"), std::string::npos) << none.message;
}

TEST(CalibratorSimTest, TooLittleImageCoverageIsRefused) {
  // Five Stationary images, of each panel only the two tags nearest the middle of the target in
  // the image (8 corners per view, the homography minimum of the options): the plane
  // orientations that calibrate well in StationaryIsAccepted..., seen through a ~100 x 60 px
  // window. (All 30 images through the window still give fx to 5 %, and are accepted.)
  const TargetModel target = testing::PaperTarget();
  const testing::ManoeuvreRun run =
      RunManoeuvre(target, LocalPath::kStationary, testing::NearTestCamera(), 3, kSigmaPx);
  CalibrationData data = KeepTwoLargestPatches(ToCalibrationData(target, run));
  data.images.resize(5);
  for (CalibrationImage& image : data.images) {
    Eigen::Vector2d middle = Eigen::Vector2d::Zero();
    for (const PatchView& patch : image.patches) {
      for (const Eigen::Vector2d& uv : patch.pixels) middle += uv / image.NumPoints();
    }
    for (PatchView& patch : image.patches) {
      // Tags are 4 consecutive corners; rank them by their centre's distance to the middle.
      std::vector<std::pair<double, std::size_t>> tags;
      for (std::size_t t = 0; t < patch.size() / 4; ++t) {
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        for (int c = 0; c < 4; ++c) centre += patch.pixels[4 * t + c] / 4.0;
        tags.push_back({(centre - middle).norm(), t});
      }
      std::sort(tags.begin(), tags.end());
      PatchView kept = patch;
      kept.points_target.clear();
      kept.pixels.clear();
      for (std::size_t k = 0; k < 2; ++k) {
        for (int c = 0; c < 4; ++c) {
          kept.points_target.push_back(patch.points_target[4 * tags[k].second + c]);
          kept.pixels.push_back(patch.pixels[4 * tags[k].second + c]);
        }
      }
      patch = kept;
    }
  }
  const CalibrationResult result = CalibrateCamera(data, CalibrationOptions{});
  EXPECT_EQ(result.status, CalibrationStatus::kRefused);
  EXPECT_NE(result.message.find("degenerate views"), std::string::npos) << result.message;
}

TEST(CalibratorSimTest, ReportedStandardDeviationsMatchTheErrorsOverSeeds) {
  // Over independent noise draws the normalized errors (estimate - truth) / std must have unit
  // spread: the covariance is neither optimistic nor pessimistic.
  const TargetModel target = testing::PaperTarget();
  const WorldCamera camera = testing::TestCamera();
  constexpr int kSeeds = 20;
  Eigen::Vector4d sum_z2 = Eigen::Vector4d::Zero();
  for (int seed = 0; seed < kSeeds; ++seed) {
    const testing::ManoeuvreRun run =
        RunManoeuvre(target, LocalPath::kRotationOnly, camera, 100 + seed, kSigmaPx);
    const CalibrationResult r = CalibrateCamera(ToCalibrationData(target, run), {});
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::Vector4d z = (r.camera.params.head<4>() - camera.camera.params.head<4>())
                                  .cwiseQuotient(r.param_std.head<4>());
    sum_z2 += z.cwiseAbs2();
  }
  const Eigen::Vector4d rms_z = (sum_z2 / kSeeds).cwiseSqrt();
  for (int i = 0; i < 4; ++i) {
    // chi2 with 20 dof: 99 % of the time within [0.6, 1.45] for a correct std.
    EXPECT_GT(rms_z[i], 0.5) << "param " << i;
    EXPECT_LT(rms_z[i], 1.6) << "param " << i;
  }
}

}  // namespace
}  // namespace camnet
