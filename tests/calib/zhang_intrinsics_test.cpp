// Zhang's closed form and the plane homographies it starts from, against synthetic cameras:
// exact recovery from exact homographies, and the conditioning numbers that decide degeneracy.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "camnet/calib/homography.h"
#include "camnet/calib/zhang_intrinsics.h"
#include "camnet/geometry/so3.h"

namespace camnet {
namespace {

Eigen::Matrix3d TrueK() {
  Eigen::Matrix3d K;
  K << 790.0, 0.0, 324.0, 0.0, 786.0, 236.0, 0.0, 0.0, 1.0;
  return K;
}

// A plane 1.5 m ahead, tilted by the rotation vector `tilt`, shifted by `offset`.
Eigen::Isometry3d PlanePose(const Eigen::Vector3d& tilt, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d T_cam_plane = Eigen::Isometry3d::Identity();
  T_cam_plane.linear() = ExpSO3(tilt);
  T_cam_plane.translation() = Eigen::Vector3d(0.0, 0.0, 1.5) + offset;
  return T_cam_plane;
}

Eigen::Matrix3d ExactHomography(const Eigen::Matrix3d& K, const Eigen::Isometry3d& T_cam_plane) {
  Eigen::Matrix3d Rt;
  Rt << T_cam_plane.linear().col(0), T_cam_plane.linear().col(1), T_cam_plane.translation();
  return K * Rt;
}

// A 6x6 grid of 4 cm spacing centred on the plane origin, projected with `K`, plus noise.
void GridView(const Eigen::Matrix3d& K, const Eigen::Isometry3d& T_cam_plane, double sigma_px,
              std::mt19937_64& rng, std::vector<Eigen::Vector2d>* plane,
              std::vector<Eigen::Vector2d>* pixels) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  plane->clear();
  pixels->clear();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const Eigen::Vector2d p(0.04 * (i - 2.5), 0.04 * (j - 2.5));
      const Eigen::Vector3d q = K * (T_cam_plane * Eigen::Vector3d(p.x(), p.y(), 0.0));
      plane->push_back(p);
      pixels->push_back(q.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng)));
    }
  }
}

Eigen::Matrix3d NoisyHomography(const Eigen::Isometry3d& T_cam_plane, double sigma_px,
                                std::mt19937_64& rng) {
  std::vector<Eigen::Vector2d> plane, pixels;
  GridView(TrueK(), T_cam_plane, sigma_px, rng, &plane, &pixels);
  return EstimateHomography(plane, pixels);
}

const std::vector<Eigen::Isometry3d>& TiltedPlanes() {
  static const std::vector<Eigen::Isometry3d> planes = {
      PlanePose({0.5, 0.1, 0.0}, {-0.2, 0.0, 0.0}), PlanePose({-0.1, 0.6, 0.2}, {0.1, 0.1, 0.3}),
      PlanePose({0.2, -0.5, -0.1}, {0.2, -0.1, -0.2}),
      PlanePose({-0.4, -0.2, 0.3}, {0.0, 0.2, 0.1})};
  return planes;
}

TEST(HomographyTest, ExactPointsGiveTheProjectiveMapAndThePose) {
  std::mt19937_64 rng(7);
  const Eigen::Isometry3d T_cam_plane = TiltedPlanes()[1];
  std::vector<Eigen::Vector2d> plane, pixels;
  GridView(TrueK(), T_cam_plane, 0.0, rng, &plane, &pixels);
  const Eigen::Matrix3d H = EstimateHomography(plane, pixels);
  Eigen::Matrix3d expected = ExactHomography(TrueK(), T_cam_plane);
  expected /= expected(2, 2);
  // cv::findHomography's LM stops at ~1e-7 relative.
  EXPECT_LT((H - expected).norm() / expected.norm(), 1e-5);

  const Eigen::Isometry3d T = PoseFromHomography(TrueK(), H);
  EXPECT_LT((T.translation() - T_cam_plane.translation()).norm(), 1e-5);
  EXPECT_LT(LogSO3(T.linear() * T_cam_plane.linear().transpose()).norm(), 1e-5);

  // Exactly: from the exact homography.
  const Eigen::Isometry3d T_exact =
      PoseFromHomography(TrueK(), ExactHomography(TrueK(), T_cam_plane));
  EXPECT_LT((T_exact.translation() - T_cam_plane.translation()).norm(), 1e-12);
  EXPECT_LT(LogSO3(T_exact.linear() * T_cam_plane.linear().transpose()).norm(), 1e-12);
}

TEST(HomographyTest, PoseFromANegativelyScaledHomographyIsStillInFront) {
  const Eigen::Isometry3d T_cam_plane = TiltedPlanes()[0];
  const Eigen::Isometry3d T =
      PoseFromHomography(TrueK(), -3.0 * ExactHomography(TrueK(), T_cam_plane));
  EXPECT_GT(T.translation().z(), 0.0);
  EXPECT_LT((T.translation() - T_cam_plane.translation()).norm(), 1e-9);
}

TEST(HomographyTest, RejectsTooFewOrMismatchedPoints) {
  const std::vector<Eigen::Vector2d> three(3, Eigen::Vector2d::Zero());
  EXPECT_THROW(EstimateHomography(three, three), std::invalid_argument);
  const std::vector<Eigen::Vector2d> four(4, Eigen::Vector2d::Zero());
  EXPECT_THROW(EstimateHomography(four, three), std::invalid_argument);
}

TEST(ZhangIntrinsicsTest, ExactHomographiesGiveTheExactCamera) {
  std::vector<Eigen::Matrix3d> H;
  for (const Eigen::Isometry3d& T : TiltedPlanes()) H.push_back(7.0 * ExactHomography(TrueK(), T));
  const ZhangIntrinsics z = EstimateZhangIntrinsics(H, 640, 480);
  ASSERT_TRUE(z.valid) << z.message;
  EXPECT_LT((z.K - TrueK()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(z.null_space_ratio, 1e-9);
  EXPECT_GT(z.relative_sigma4, 1e-3);
}

TEST(ZhangIntrinsicsTest, TwoNonParallelPlanesAreTheMinimum) {
  const std::vector<Eigen::Matrix3d> H = {ExactHomography(TrueK(), TiltedPlanes()[0]),
                                          ExactHomography(TrueK(), TiltedPlanes()[1])};
  const ZhangIntrinsics z = EstimateZhangIntrinsics(H, 640, 480);
  ASSERT_TRUE(z.valid) << z.message;
  EXPECT_LT((z.K - TrueK()).cwiseAbs().maxCoeff(), 1e-6);

  const ZhangIntrinsics one = EstimateZhangIntrinsics({H[0]}, 640, 480);
  EXPECT_FALSE(one.valid);
  EXPECT_LT(one.relative_sigma4, 1e-12);
  EXPECT_FALSE(EstimateZhangIntrinsics({}, 640, 480).valid);
}

TEST(ZhangIntrinsicsTest, ParallelPlanesLeaveTheSystemRankDeficient) {
  // Same orientation, different positions: the views repeat the same two constraints.
  std::vector<Eigen::Matrix3d> H;
  const Eigen::Vector3d tilt(0.4, 0.3, 0.1);
  for (const Eigen::Vector3d& offset :
       {Eigen::Vector3d(-0.3, 0.0, 0.0), Eigen::Vector3d(0.2, 0.1, 0.4),
        Eigen::Vector3d(0.0, -0.2, -0.3), Eigen::Vector3d(0.3, 0.2, 0.8)}) {
    H.push_back(ExactHomography(TrueK(), PlanePose(tilt, offset)));
  }
  const ZhangIntrinsics z = EstimateZhangIntrinsics(H, 640, 480);
  EXPECT_LT(z.relative_sigma4, 1e-10);
}

TEST(ZhangIntrinsicsTest, RelativeSigma4SeparatesNoisyParallelFromNoisyTiltedViews) {
  std::mt19937_64 rng(11);
  constexpr double kSigmaPx = 0.3;
  std::vector<Eigen::Matrix3d> tilted, parallel;
  for (int rep = 0; rep < 5; ++rep) {
    for (const Eigen::Isometry3d& T : TiltedPlanes()) {
      tilted.push_back(NoisyHomography(T, kSigmaPx, rng));
      // Same positions, one common orientation.
      const Eigen::Vector3d offset = T.translation() - Eigen::Vector3d(0.0, 0.0, 1.5);
      parallel.push_back(NoisyHomography(PlanePose({0.4, 0.3, 0.1}, offset), kSigmaPx, rng));
    }
  }
  const ZhangIntrinsics good = EstimateZhangIntrinsics(tilted, 640, 480);
  const ZhangIntrinsics bad = EstimateZhangIntrinsics(parallel, 640, 480);
  ASSERT_TRUE(good.valid) << good.message;
  EXPECT_LT((good.K - TrueK()).cwiseAbs().maxCoeff(), 0.02 * 790.0);
  // The default threshold (CalibrationOptions::min_zhang_relative_sigma4) lies in between.
  EXPECT_GT(good.relative_sigma4, 0.05);
  EXPECT_LT(bad.relative_sigma4, 0.01);
}

TEST(ZhangIntrinsicsTest, RejectsBadInput) {
  EXPECT_THROW(EstimateZhangIntrinsics({}, 0, 480), std::invalid_argument);
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  H(0, 0) = std::nan("");
  EXPECT_THROW(EstimateZhangIntrinsics({H, H}, 640, 480), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
