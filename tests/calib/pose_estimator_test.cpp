// The per-detection pose measurement: exact on exact data, and its 6x6 covariance in the ⊞
// convention matches the actual scatter of the estimates (Monte Carlo), with and without the
// intrinsics' uncertainty; detections that cannot give a trustworthy pose give none.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "calib/calib_sim_runs.h"
#include "camnet/calib/pose_estimator.h"
#include "camnet/geometry/pose3.h"

namespace camnet {
namespace {

struct Scene {
  TargetModel target = testing::PaperTarget();
  WorldCamera camera = testing::TestCamera();
  testing::ManoeuvreRun run;  // noise-free Stationary images
  Scene() { run = testing::RunManoeuvre(target, LocalPath::kStationary, camera, 9, 0.0, 1); }
  const ImageObservation& exact() const { return run.observations.at(0); }
  const Eigen::Isometry3d& truth() const { return run.T_cam_robot.at(0); }
};

ImageObservation AddNoise(ImageObservation observation, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  for (TagObservation& tag : observation.tags) {
    for (Eigen::Vector2d& uv : tag.corners) uv += Eigen::Vector2d(noise(rng), noise(rng));
  }
  return observation;
}

// Mean NEES of the estimates against the truth, and the sample covariance of the errors.
struct MonteCarlo {
  double mean_nees = 0.0;
  Mat6 sample_covariance = Mat6::Zero();
  Mat6 mean_predicted = Mat6::Zero();
};

TEST(PoseEstimatorTest, ExactDetectionsGiveTheExactPose) {
  const Scene scene;
  ASSERT_GE(scene.exact().tags.size(), 8u);
  const auto z = EstimateTargetPose(scene.camera.camera, scene.target, scene.exact(), {});
  ASSERT_TRUE(z.has_value());
  EXPECT_LT(BoxMinus(z->T_cam_robot, scene.truth()).norm(), 1e-8);
  EXPECT_LT(z->rms_px, 1e-6);
  EXPECT_EQ(z->num_points, static_cast<int>(4 * scene.exact().tags.size()));
  EXPECT_EQ(z->cam, scene.exact().cam);
  EXPECT_EQ(z->t_ns, scene.exact().t_ns);
}

MonteCarlo RunMonteCarlo(const Scene& scene, const PoseEstimateOptions& options,
                         const Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>* intrinsics,
                         int trials, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  MonteCarlo mc;
  std::vector<Vec6> errors;
  for (int k = 0; k < trials; ++k) {
    CameraModel camera = scene.camera.camera;
    if (intrinsics != nullptr) {
      // The estimator is handed a camera that is wrong by a draw from the intrinsics covariance.
      const Eigen::LLT<Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>> llt(*intrinsics);
      IntrinsicsVector n;
      for (int i = 0; i < kNumIntrinsics; ++i) n[i] = unit(rng);
      camera.params += llt.matrixL() * n;
    }
    const auto z = EstimateTargetPose(
        camera, scene.target, AddNoise(scene.exact(), options.pixel_sigma_px, rng), options);
    EXPECT_TRUE(z.has_value());
    if (!z) continue;
    const Vec6 e = BoxMinus(z->T_cam_robot, scene.truth());
    errors.push_back(e);
    mc.mean_nees += e.dot(z->covariance.ldlt().solve(e)) / trials;
    mc.mean_predicted += z->covariance / trials;
  }
  for (const Vec6& e : errors) mc.sample_covariance += e * e.transpose() / errors.size();
  return mc;
}

TEST(PoseEstimatorTest, CovarianceMatchesTheScatterOfTheEstimates) {
  const Scene scene;
  PoseEstimateOptions options;
  options.pixel_sigma_px = 0.3;
  constexpr int kTrials = 400;
  const MonteCarlo mc = RunMonteCarlo(scene, options, nullptr, kTrials, 21);
  // NEES of a 6-dof estimate with the right covariance: mean 6, std of the mean sqrt(12 / N).
  EXPECT_NEAR(mc.mean_nees, 6.0, 4.0 * std::sqrt(12.0 / kTrials));
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::sqrt(mc.sample_covariance(i, i)), std::sqrt(mc.mean_predicted(i, i)),
                0.15 * std::sqrt(mc.mean_predicted(i, i)))
        << "component " << i;
  }
}

TEST(PoseEstimatorTest, IntrinsicsUncertaintyIsPropagatedIntoTheCovariance) {
  const Scene scene;
  Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics> intrinsics =
      Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>::Zero();
  // A calibration's typical uncertainty (px for fx..cy), fx and fy correlated as they are.
  intrinsics.diagonal().head<5>() << 9.0, 9.0, 4.0, 9.0, 4e-4;
  intrinsics(0, 1) = intrinsics(1, 0) = 8.5;
  // The fixed distortion terms stay exactly fixed; LLT needs them nonzero, so a negligible
  // variance stands in.
  intrinsics.diagonal().tail<4>().setConstant(1e-16);

  PoseEstimateOptions without;
  without.pixel_sigma_px = 0.3;
  PoseEstimateOptions with = without;
  with.intrinsics_covariance = intrinsics;
  constexpr int kTrials = 400;
  const MonteCarlo mc = RunMonteCarlo(scene, with, &intrinsics, kTrials, 22);
  EXPECT_NEAR(mc.mean_nees, 6.0, 4.0 * std::sqrt(12.0 / kTrials));
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::sqrt(mc.sample_covariance(i, i)), std::sqrt(mc.mean_predicted(i, i)),
                0.15 * std::sqrt(mc.mean_predicted(i, i)))
        << "component " << i;
  }
  // The pixel-only covariance is overconfident for this scatter.
  const auto z = EstimateTargetPose(scene.camera.camera, scene.target, scene.exact(), without);
  ASSERT_TRUE(z.has_value());
  EXPECT_LT(z->covariance.trace(), 0.5 * mc.mean_predicted.trace());
}

TEST(PoseEstimatorTest, ResidualVarianceScalingFollowsTheActualNoise) {
  const Scene scene;
  std::mt19937_64 rng(5);
  PoseEstimateOptions known;
  known.pixel_sigma_px = 0.3;
  PoseEstimateOptions residual = known;
  residual.covariance_scaling = CovarianceScaling::kResidualVariance;
  // Noise three times what the known sigma claims: only the residual estimate notices.
  const ImageObservation noisy = AddNoise(scene.exact(), 0.9, rng);
  const auto a = EstimateTargetPose(scene.camera.camera, scene.target, noisy, known);
  const auto b = EstimateTargetPose(scene.camera.camera, scene.target, noisy, residual);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(std::sqrt(b->covariance(0, 0) / a->covariance(0, 0)), 3.0, 0.5);
}

TEST(PoseEstimatorTest, UntrustworthyDetectionsGiveNoMeasurement) {
  const Scene scene;
  const CameraModel& camera = scene.camera.camera;

  ImageObservation one_tag = scene.exact();
  one_tag.tags.resize(1);  // 4 points < min_points 8
  EXPECT_FALSE(EstimateTargetPose(camera, scene.target, one_tag, {}).has_value());

  ImageObservation unknown = scene.exact();
  for (TagObservation& tag : unknown.tags) tag.tag_id += 1000;  // not on the target
  EXPECT_FALSE(EstimateTargetPose(camera, scene.target, unknown, {}).has_value());

  // Two tags' ids swapped: the corners contradict the target, the fit's RMS gives it away
  // (with the outlier-tag rule off; it is on by default, next test).
  ImageObservation swapped = scene.exact();
  std::swap(swapped.tags[0].tag_id, swapped.tags[swapped.tags.size() - 1].tag_id);
  PoseEstimateOptions strict;
  strict.max_outlier_tags = 0;
  EXPECT_FALSE(EstimateTargetPose(camera, scene.target, swapped, strict).has_value());
  // Three wrong tags are more than the default two the rule may drop.
  ImageObservation three = scene.exact();
  for (int i = 0; i < 3; ++i) {
    three.tags[i].corners[0] += Eigen::Vector2d(30.0, 0.0);
    three.tags[i].corners[2] += Eigen::Vector2d(0.0, -30.0);
  }
  EXPECT_FALSE(EstimateTargetPose(camera, scene.target, three, {}).has_value());
}

// A wrong id or displaced corners spoil one tag, not the image: the tag that fits worst is
// dropped (max_outlier_tags) and the rest give the exact pose.
TEST(PoseEstimatorTest, AnOutlierTagIsDroppedNotTheImage) {
  const Scene scene;
  const CameraModel& camera = scene.camera.camera;
  const int n = static_cast<int>(scene.exact().tags.size());
  ImageObservation swapped = scene.exact();
  std::swap(swapped.tags[0].tag_id, swapped.tags[n - 1].tag_id);
  const auto z = EstimateTargetPose(camera, scene.target, swapped, {});
  ASSERT_TRUE(z.has_value());
  EXPECT_EQ(z->num_points, 4 * (n - 2));
  EXPECT_LT(BoxMinus(z->T_cam_robot, scene.truth()).norm(), 1e-8);

  ImageObservation displaced = scene.exact();
  for (Eigen::Vector2d& corner : displaced.tags[n / 2].corners) corner += Eigen::Vector2d(30, 20);
  const auto d = EstimateTargetPose(camera, scene.target, displaced, {});
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->num_points, 4 * (n - 1));
  EXPECT_LT(BoxMinus(d->T_cam_robot, scene.truth()).norm(), 1e-8);
}

TEST(PoseEstimatorTest, DuplicatedAndForeignTagsAreIgnored) {
  const Scene scene;
  ImageObservation extra = scene.exact();
  TagObservation foreign = extra.tags[0];
  foreign.tag_id = 500;  // not on the target
  extra.tags.push_back(foreign);
  TagObservation copy = extra.tags[1];
  copy.corners[0] += Eigen::Vector2d(40.0, 0.0);
  extra.tags.push_back(copy);  // tag 1's id twice: both copies dropped
  const auto z = EstimateTargetPose(scene.camera.camera, scene.target, extra, {});
  ASSERT_TRUE(z.has_value());
  EXPECT_EQ(z->num_points, static_cast<int>(4 * (scene.exact().tags.size() - 1)));
  EXPECT_LT(BoxMinus(z->T_cam_robot, scene.truth()).norm(), 1e-8);
}

TEST(PoseEstimatorTest, RejectsMalformedInput) {
  const Scene scene;
  const std::vector<Eigen::Vector3d> points(8, Eigen::Vector3d::Zero());
  const std::vector<Eigen::Vector2d> pixels(7, Eigen::Vector2d::Zero());
  EXPECT_THROW(EstimatePose(scene.camera.camera, points, pixels, {}), std::invalid_argument);
  PoseEstimateOptions bad;
  bad.min_points = 3;
  EXPECT_THROW(EstimateTargetPose(scene.camera.camera, scene.target, scene.exact(), bad),
               std::invalid_argument);
  CameraModel no_camera;
  EXPECT_THROW(EstimateTargetPose(no_camera, scene.target, scene.exact(), {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace camnet
