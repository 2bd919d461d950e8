// UndistortToNormalized must be the exact inverse of Project inside the image, agree with
// OpenCV's iterative undistortPoints, and fail loudly where the model has no inverse.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "camera/random_camera.h"
#include "camnet/camera/camera_model.h"

namespace camnet {
namespace {

using testing::RandomCamera;
using testing::RandomPixel;
using testing::RandomPointInView;

TEST(UndistortTest, InvertsProjectEverywhereInTheImage) {
  std::mt19937_64 rng(29);
  double worst_px = 0.0;
  for (int c = 0; c < 50; ++c) {
    const CameraModel camera = RandomCamera(rng);
    // The four corners are where distortion is strongest.
    std::vector<Eigen::Vector2d> pixels = {{-0.5, -0.5},
                                           {camera.width - 0.5, -0.5},
                                           {-0.5, camera.height - 0.5},
                                           {camera.width - 0.5, camera.height - 0.5}};
    for (int i = 0; i < 100; ++i) pixels.push_back(RandomPixel(camera, rng));
    for (const Eigen::Vector2d& uv : pixels) {
      const Eigen::Vector3d ray = camera.Unproject(uv);
      EXPECT_EQ(ray.z(), 1.0);
      Eigen::Vector2d reprojected;
      ASSERT_TRUE(camera.Project(ray, &reprojected));
      worst_px = std::max(worst_px, (reprojected - uv).norm());
    }
  }
  EXPECT_LE(worst_px, 1e-9);
}

TEST(UndistortTest, RecoversTheNormalizedCoordinatesOfAProjectedPoint) {
  std::mt19937_64 rng(31);
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const CameraModel camera = RandomCamera(rng);
    const Eigen::Vector3d p_cam = RandomPointInView(camera, rng);
    Eigen::Vector2d uv;
    ASSERT_TRUE(camera.Project(p_cam, &uv));
    const Eigen::Vector2d xy = camera.UndistortToNormalized(uv);
    worst = std::max(worst, (xy - p_cam.head<2>() / p_cam.z()).norm());
  }
  // 1e-9 px at fx >= 576 px is below 2e-12 in normalized units.
  EXPECT_LE(worst, 1e-11);
}

TEST(UndistortTest, AgreesWithOpenCvUndistortPoints) {
  std::mt19937_64 rng(37);
  double worst = 0.0;
  for (int c = 0; c < 20; ++c) {
    const CameraModel camera = RandomCamera(rng);
    std::vector<cv::Point2d> pixels;
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d uv = RandomPixel(camera, rng);
      pixels.emplace_back(uv.x(), uv.y());
    }
    cv::Mat K(3, 3, CV_64F), D(1, 5, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) K.at<double>(r, k) = camera.K()(r, k);
    for (int k = 0; k < 5; ++k) D.at<double>(0, k) = camera.Distortion()[k];
    // OpenCV's default stops after 5 fixed-point steps; ask it to run to convergence so the
    // comparison measures the models, not OpenCV's default tolerance.
    std::vector<cv::Point2d> reference;
    cv::undistortPoints(
        pixels, reference, K, D, cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 1000, 1e-14));
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const Eigen::Vector2d xy = camera.UndistortToNormalized({pixels[i].x, pixels[i].y});
      worst = std::max(worst, (xy - Eigen::Vector2d(reference[i].x, reference[i].y)).norm());
    }
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(UndistortTest, DistortNormalizedJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(41);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const CameraModel camera = RandomCamera(rng);
    const Eigen::Vector3d p = RandomPointInView(camera, rng);
    const Eigen::Vector2d xy = p.head<2>() / p.z();
    Eigen::Matrix2d J;
    camera.DistortNormalized(xy, &J);
    Eigen::Matrix2d J_num;
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d plus = xy, minus = xy;
      plus[k] += h;
      minus[k] -= h;
      J_num.col(k) = (camera.DistortNormalized(plus) - camera.DistortNormalized(minus)) / (2 * h);
    }
    worst = std::max(worst, (J - J_num).norm() / J_num.norm());
  }
  EXPECT_LE(worst, 1e-6);
}

TEST(UndistortTest, ThrowsWhereTheDistortionHasNoInverse) {
  // Pure barrel distortion r_d = r (1 - 0.5 r²) peaks at r_d = 0.544 (r = 0.816): a distorted
  // radius of 0.8 has no preimage at all.
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 500.0, 500.0, 320.0, 240.0, -0.5, 0.0, 0.0, 0.0, 0.0;
  const Eigen::Vector2d beyond_fold(320.0 + 500.0 * 0.8, 240.0);
  EXPECT_THROW(camera.UndistortToNormalized(beyond_fold), std::runtime_error);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(camera.UndistortToNormalized({nan, 1.0}), std::runtime_error);
  // Inside the fold the same camera inverts fine.
  const Eigen::Vector2d inside(320.0 + 500.0 * 0.4, 240.0 + 500.0 * 0.1);
  Eigen::Vector2d reprojected;
  ASSERT_TRUE(camera.Project(camera.Unproject(inside), &reprojected));
  EXPECT_LE((reprojected - inside).norm(), 1e-9);
}

}  // namespace
}  // namespace camnet
