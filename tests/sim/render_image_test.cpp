// Pixel-level properties of rendered images: seeding, the sensor model's statistics, the
// exposure gain, the fixed background, area-exact anti-aliasing, thread safety, bad input.

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <thread>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/sim/renderer.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

CameraModel TestCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 790.0, 787.0, 322.4, 238.1, -0.12, 0.06, 4e-4, -3e-4, 0.0;
  return camera;
}

const TargetModel& ImagePaperTarget() {
  static const TargetModel target =
      LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  return target;
}

// 2 m in front of panel 0's printed face, looking at its centre, the face upright.
Eigen::Isometry3d InFrontOfPanel0(double distance) {
  Eigen::Isometry3d T_cam_panel = Eigen::Isometry3d::Identity();
  T_cam_panel.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  T_cam_panel.translation() = Eigen::Vector3d(0.0, 0.0, distance);
  return T_cam_panel * ImagePaperTarget().panels()[0].T_robot_panel.inverse();
}

// Looking away from the target: only the background is in view.
Eigen::Isometry3d LookingAway() {
  Eigen::Isometry3d T_cam_panel = Eigen::Isometry3d::Identity();
  T_cam_panel.translation() = Eigen::Vector3d(0.0, 0.0, -2.0);
  return T_cam_panel * ImagePaperTarget().panels()[0].T_robot_panel.inverse();
}

RenderOptions FlatNoiseless() {
  RenderOptions options;
  options.noise_sigma = 0.0;
  options.background_texture = 0.0;
  options.exposure_min = options.exposure_max = 1.0;
  return options;
}

double Mean(const RenderedImage& image) {
  double sum = 0.0;
  for (const std::uint8_t p : image.pixels) sum += p;
  return sum / image.pixels.size();
}

TEST(RendererImage, HasTheCameraSize) {
  const Renderer renderer(ImagePaperTarget(), RenderOptions{});
  const RenderedImage image = renderer.Render(TestCamera(), InFrontOfPanel0(2.0), 3);
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);
  EXPECT_EQ(image.pixels.size(), 640u * 480u);
}

TEST(RendererImage, SameSeedGivesIdenticalPixelsAndDifferentSeedsDifferentNoise) {
  const Renderer renderer(ImagePaperTarget(), RenderOptions{});
  const Eigen::Isometry3d pose = InFrontOfPanel0(2.0);
  const RenderedImage a = renderer.Render(TestCamera(), pose, 5);
  // Something else in between must not change what seed 5 gives.
  renderer.Render(TestCamera(), InFrontOfPanel0(1.5), 6);
  const RenderedImage b = renderer.Render(TestCamera(), pose, 5);
  EXPECT_EQ(a.pixels, b.pixels);
  // A fresh renderer builds the same maps and background.
  EXPECT_EQ(Renderer(ImagePaperTarget(), RenderOptions{}).Render(TestCamera(), pose, 5).pixels,
            a.pixels);

  const RenderedImage c = renderer.Render(TestCamera(), pose, 6);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) differing += a.pixels[i] != c.pixels[i];
  // With sigma = 2 grey levels, a pixel keeps its rounded value with probability ~0.2.
  EXPECT_GT(differing, a.pixels.size() / 2);
}

TEST(RendererImage, SensorNoiseIsWhiteGaussianWithTheConfiguredSigma) {
  RenderOptions options = FlatNoiseless();
  options.noise_sigma = 3.0;
  const Renderer renderer(ImagePaperTarget(), options);
  const RenderedImage image = renderer.Render(TestCamera(), LookingAway(), 17);
  double sum = 0.0, sum_sq = 0.0, sum_lag = 0.0;
  const double level = options.background_level;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const double e = image.at(v, u) - level;
      sum += e;
      sum_sq += e * e;
      if (u > 0) sum_lag += e * (image.at(v, u - 1) - level);
    }
  }
  const double n = image.pixels.size();
  const double variance = sum_sq / n;
  EXPECT_NEAR(sum / n, 0.0, 0.03);
  // Rounding to integers adds 1/12 to the variance.
  EXPECT_NEAR(std::sqrt(variance), std::sqrt(9.0 + 1.0 / 12.0), 0.03);
  // Added after the blur: neighbouring pixels are uncorrelated.
  EXPECT_LT(std::abs(sum_lag / n) / variance, 0.01);
}

TEST(RendererImage, ExposureGainScalesTheWholeImage) {
  RenderOptions options = FlatNoiseless();
  options.exposure_min = options.exposure_max = 1.3;
  const RenderedImage image =
      Renderer(ImagePaperTarget(), options).Render(TestCamera(), LookingAway(), 1);
  const auto expected = static_cast<std::uint8_t>(std::lround(1.3 * options.background_level));
  for (const std::uint8_t p : image.pixels) ASSERT_EQ(p, expected);
}

TEST(RendererImage, ExposureIsDrawnUniformlyPerImage) {
  RenderOptions options = FlatNoiseless();
  options.exposure_min = 0.8;
  options.exposure_max = 1.2;
  const Renderer renderer(ImagePaperTarget(), options);
  const int n = 200;
  int low = 0, high = 0;
  double min_gain = 10.0, max_gain = 0.0;
  for (int seed = 0; seed < n; ++seed) {
    const double gain =
        Mean(renderer.Render(TestCamera(), LookingAway(), seed)) / options.background_level;
    min_gain = std::min(min_gain, gain);
    max_gain = std::max(max_gain, gain);
    (gain < 1.0 ? low : high)++;
  }
  // Rounding to grey levels blurs the gain by 0.5 / 120.
  EXPECT_GE(min_gain, 0.8 - 0.005);
  EXPECT_LE(max_gain, 1.2 + 0.005);
  EXPECT_LT(min_gain, 0.82);
  EXPECT_GT(max_gain, 1.18);
  // Binomial(200, 1/2): 4 sigma is 28.
  EXPECT_NEAR(low, n / 2, 28);
  EXPECT_EQ(low + high, n);
}

TEST(RendererImage, BackgroundIsFixedPerCameraAndSeededByBackgroundSeed) {
  RenderOptions options;
  options.noise_sigma = 0.0;
  options.exposure_min = options.exposure_max = 1.0;
  const Renderer renderer(ImagePaperTarget(), options);
  const RenderedImage a = renderer.Render(TestCamera(), LookingAway(), 1);
  EXPECT_EQ(renderer.Render(TestCamera(), LookingAway(), 2).pixels, a.pixels);
  // Textured: far from flat.
  double sum_sq = 0.0;
  const double mean = Mean(a);
  for (const std::uint8_t p : a.pixels) sum_sq += (p - mean) * (p - mean);
  EXPECT_GT(std::sqrt(sum_sq / a.pixels.size()), 10.0);

  options.background_seed = 99;
  const RenderedImage b =
      Renderer(ImagePaperTarget(), options).Render(TestCamera(), LookingAway(), 1);
  EXPECT_NE(b.pixels, a.pixels);
}

TEST(RendererImage, CacheEvictionRebuildsTheSameCamera) {
  RenderOptions options;
  options.max_cached_cameras = 1;
  const Renderer renderer(ImagePaperTarget(), options);
  CameraModel other = TestCamera();
  other.params[kIndexFx] = 800.0;
  const RenderedImage first = renderer.Render(TestCamera(), InFrontOfPanel0(2.0), 4);
  renderer.Render(other, InFrontOfPanel0(2.0), 4);
  EXPECT_EQ(renderer.Render(TestCamera(), InFrontOfPanel0(2.0), 4).pixels, first.pixels);
}

TEST(RendererImage, AntiAliasingConservesEachTagsArea) {
  // Fronto-parallel, undistorted, no blur, no shading: over a window of white paper around
  // the centre tag the grey sum must equal white * area - (white - black) * black area,
  // with the black area counted from libapriltag's own pattern of that tag.
  const TargetModel& target = ImagePaperTarget();
  const TargetTag* tag = target.FindTag(target.panels()[0].tag_ids[4]);
  ASSERT_NE(tag, nullptr);
  ASSERT_LT(tag->center_panel.norm(), 1e-12) << "expected the centre tag at the panel centre";
  apriltag_family_t* family = tag36h11_create();
  image_u8_t* pattern = apriltag_to_image(family, tag->id);
  int black_modules = 0;
  for (int r = 0; r < pattern->height; ++r) {
    for (int c = 0; c < pattern->width; ++c)
      black_modules += pattern->buf[r * pattern->stride + c] == 0;
  }
  image_u8_destroy(pattern);
  tag36h11_destroy(family);

  CameraModel camera = TestCamera();
  camera.params.tail<5>().setZero();
  camera.params[kIndexFy] = camera.params[kIndexFx];
  RenderOptions options = FlatNoiseless();
  options.blur_sigma_px = 0.0;
  options.panel_shading = 0.0;
  for (const double distance : {0.9, 1.3, 2.1}) {
    SCOPED_TRACE(::testing::Message() << "distance " << distance);
    const RenderedImage image =
        Renderer(target, options).Render(camera, InFrontOfPanel0(distance), 1);
    const double module_px = camera.fx() * tag->size / 8.0 / distance;
    // Window: the bordered tag (5 modules from its centre) plus 0.6 module of white paper,
    // clear of the neighbouring tags (15 mm = 2.2 modules away from the black square).
    const double half = 5.6 * module_px;
    const int u0 = static_cast<int>(std::floor(camera.cx() - half));
    const int u1 = static_cast<int>(std::ceil(camera.cx() + half));
    const int v0 = static_cast<int>(std::floor(camera.cy() - half));
    const int v1 = static_cast<int>(std::ceil(camera.cy() + half));
    double sum = 0.0;
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) sum += image.at(v, u);
    }
    const double area = static_cast<double>(u1 - u0 + 1) * (v1 - v0 + 1);
    const double black_area = black_modules * module_px * module_px;
    const double expected =
        options.white_level * area - (options.white_level - options.black_level) * black_area;
    // 8-bit rounding of each pixel is at most 0.5 per pixel and averages out; allow 0.3% of
    // the tag's total contrast.
    EXPECT_NEAR(sum, expected, 0.003 * (options.white_level - options.black_level) * black_area);
  }
}

TEST(RendererImage, ConcurrentRendersMatchSequentialOnes) {
  const Renderer renderer(ImagePaperTarget(), RenderOptions{});
  const Eigen::Isometry3d pose = InFrontOfPanel0(1.8);
  std::vector<RenderedImage> parallel(4);
  {
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i) {
      threads.emplace_back([&, i] { parallel[i] = renderer.Render(TestCamera(), pose, 100 + i); });
    }
    for (auto& t : threads) t.join();
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(parallel[i].pixels, renderer.Render(TestCamera(), pose, 100 + i).pixels);
  }
}

TEST(RendererImage, OpenCVsThreadCountDoesNotChangeThePixels) {
  const Eigen::Isometry3d pose = InFrontOfPanel0(1.7);
  const int threads = cv::getNumThreads();
  const RenderedImage pooled =
      Renderer(ImagePaperTarget(), RenderOptions{}).Render(TestCamera(), pose, 8);
  cv::setNumThreads(1);
  const RenderedImage single =
      Renderer(ImagePaperTarget(), RenderOptions{}).Render(TestCamera(), pose, 8);
  cv::setNumThreads(threads);
  EXPECT_EQ(single.pixels, pooled.pixels);
}

TEST(RendererImage, RejectsBadCamerasPosesAndOptions) {
  const Renderer renderer(ImagePaperTarget(), RenderOptions{});
  CameraModel no_focal = TestCamera();
  no_focal.params[kIndexFx] = 0.0;
  EXPECT_THROW(renderer.Render(no_focal, InFrontOfPanel0(2.0), 1), std::invalid_argument);
  // Barrel distortion this strong folds over before the image corners: no inverse map.
  CameraModel folded = TestCamera();
  folded.params[kIndexK1] = -1.0;
  folded.params[kIndexK2] = 0.0;
  EXPECT_THROW(renderer.Render(folded, InFrontOfPanel0(2.0), 1), std::invalid_argument);
  Eigen::Isometry3d nan_pose = InFrontOfPanel0(2.0);
  nan_pose.translation().x() = std::nan("");
  EXPECT_THROW(renderer.Render(TestCamera(), nan_pose, 1), std::invalid_argument);
  RenderOptions bad;
  bad.supersample = 0;
  EXPECT_THROW(Renderer(ImagePaperTarget(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
