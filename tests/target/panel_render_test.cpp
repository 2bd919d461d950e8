// RenderPanel: the printable page decodes with the real AprilTag detector to
// exactly the panel's ids, with corners where the tag geometry puts them.

#include "camnet/target/panel_render.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

constexpr double kMetresPerInch = 0.0254;

// Detected corners by id, in OpenCV pixels.
using Detections = std::map<int, std::array<Eigen::Vector2d, 4>>;

Detections Detect(const cv::Mat& gray, float quad_decimate) {
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = quad_decimate;
  detector->refine_edges = 1;
  detector->nthreads = 1;
  image_u8_t image{gray.cols, gray.rows, static_cast<int>(gray.step[0]), gray.data};
  zarray_t* found = apriltag_detector_detect(detector, &image);
  Detections out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    std::array<Eigen::Vector2d, 4> corners;
    // AprilTag puts pixel centres at +0.5 from OpenCV's.
    for (int c = 0; c < 4; ++c)
      corners[c] = Eigen::Vector2d(det->p[c][0] - 0.5, det->p[c][1] - 0.5);
    out[det->id] = corners;
  }
  apriltag_detections_destroy(found);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  return out;
}

cv::Mat AsMat(const GrayImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC1,
                 const_cast<std::uint8_t*>(image.pixels.data()));
}

TargetModel PaperTarget() {
  return LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
}

// Where the tag geometry puts a tag's corners on the page (OpenCV pixels):
// the 3x3 grid of 5.5 cm squares with 7 cm pitch, from the paper config.
std::array<Eigen::Vector2d, 4> TrueCorners(int index_on_panel, double dpi) {
  const double px_per_m = dpi / kMetresPerInch;
  const int r = index_on_panel / 3;
  const int c = index_on_panel % 3;
  const double cx = 0.07 * (c - 1);
  const double cy = 0.07 * (1 - r);
  const double h = 0.0275;
  const std::array<Eigen::Vector2d, 4> panel_xy = {
      Eigen::Vector2d(cx - h, cy - h), Eigen::Vector2d(cx + h, cy - h),
      Eigen::Vector2d(cx + h, cy + h), Eigen::Vector2d(cx - h, cy + h)};
  std::array<Eigen::Vector2d, 4> pixels;
  for (int i = 0; i < 4; ++i) {
    pixels[i] = Eigen::Vector2d((panel_xy[i].x() + 0.2159 / 2) * px_per_m - 0.5,
                                (0.2794 / 2 - panel_xy[i].y()) * px_per_m - 0.5);
  }
  return pixels;
}

// Largest corner error over the panel's 9 tags; fails unless exactly ids 9k..9k+8.
double MaxCornerError(const Detections& found, int panel, double dpi) {
  std::vector<int> ids;
  for (const auto& [id, corners] : found) ids.push_back(id);
  std::vector<int> expected;
  for (int i = 0; i < 9; ++i) expected.push_back(9 * panel + i);
  EXPECT_EQ(ids, expected);
  double worst = 0;
  for (int i = 0; i < 9; ++i) {
    const auto it = found.find(9 * panel + i);
    if (it == found.end()) continue;
    const auto truth = TrueCorners(i, dpi);
    for (int c = 0; c < 4; ++c) worst = std::max(worst, (it->second[c] - truth[c]).norm());
  }
  return worst;
}

TEST(RenderPanel, PageHasTheLetterSizeAtTheRequestedDpi) {
  const TargetModel target = PaperTarget();
  const GrayImage image = RenderPanel(target, 0, 300);
  EXPECT_EQ(image.width, 2550);   // 8.5 in
  EXPECT_EQ(image.height, 3300);  // 11 in
  EXPECT_EQ(image.pixels.size(), 2550u * 3300u);
  // The page margin and the white quiet border stay white; the black border is black.
  EXPECT_EQ(image.at(5, 5), 255);
  const auto corners = TrueCorners(0, 300);
  const int u = static_cast<int>(std::lround(corners[3].x())) + 5;  // just inside top-left
  const int v = static_cast<int>(std::lround(corners[3].y())) + 5;
  EXPECT_EQ(image.at(v, u), 0);
  EXPECT_EQ(image.at(v - 40, u - 40), 255);  // in the white border (one module = 81 px)
}

TEST(RenderPanel, PrintedPageDecodesToThePanelIdsAtTheTrueCorners) {
  const TargetModel target = PaperTarget();
  for (const double dpi : {150.0, 300.0}) {
    for (const int panel : {0, 5}) {
      const GrayImage image = RenderPanel(target, panel, dpi);
      const double error = MaxCornerError(Detect(AsMat(image), 2.0f), panel, dpi);
      EXPECT_LT(error, 0.5) << "panel " << panel << " at " << dpi << " dpi";
      RecordProperty("max_corner_error_px_" + std::to_string(static_cast<int>(dpi)),
                     std::to_string(error));
    }
  }
}

TEST(RenderPanel, ExactEdgesKeepEveryBlackSquareAtItsTrueWidthAndPlace) {
  // Detector-free check: along a pixel row through the middle of a tag's top
  // black-border module row, the summed darkness is the black square's width in
  // pixels and its centroid the tag centre; likewise down a column.
  const TargetModel target = PaperTarget();
  for (const double dpi : {97.0, 150.0, 300.0}) {
    const GrayImage image = RenderPanel(target, 1, dpi);
    const double px_per_m = dpi / kMetresPerInch;
    const double side_px = 0.055 * px_per_m;
    const double module_px = side_px / 8;
    for (int i = 0; i < 9; ++i) {
      const auto corners = TrueCorners(i, dpi);  // OpenCV pixels; +0.5 gives pixel edges
      const double left = corners[3].x() + 0.5;
      const double top = corners[3].y() + 0.5;
      const double cx = left + side_px / 2;
      const double cy = top + side_px / 2;
      const int row = static_cast<int>(std::floor(top + module_px / 2));
      const int col = static_cast<int>(std::floor(left + module_px / 2));
      double row_mass = 0, row_moment = 0, col_mass = 0, col_moment = 0;
      const int from = static_cast<int>(std::floor(left - module_px));
      const int to = static_cast<int>(std::ceil(left + side_px + module_px));
      for (int u = from; u < to; ++u) {
        const double dark = (255.0 - image.at(row, u)) / 255.0;
        row_mass += dark;
        row_moment += dark * (u + 0.5);
      }
      const int from_v = static_cast<int>(std::floor(top - module_px));
      const int to_v = static_cast<int>(std::ceil(top + side_px + module_px));
      for (int v = from_v; v < to_v; ++v) {
        const double dark = (255.0 - image.at(v, col)) / 255.0;
        col_mass += dark;
        col_moment += dark * (v + 0.5);
      }
      // Each partly covered pixel rounds to 1/255 of a pixel.
      EXPECT_NEAR(row_mass, side_px, 0.01) << "tag " << 9 + i << " at " << dpi << " dpi";
      EXPECT_NEAR(col_mass, side_px, 0.01) << "tag " << 9 + i << " at " << dpi << " dpi";
      EXPECT_NEAR(row_moment / row_mass, cx, 0.01);
      EXPECT_NEAR(col_moment / col_mass, cy, 0.01);
    }
  }
}

TEST(RenderPanel, PureBlackAndWhitePageStillDecodes) {
  // Edges snap to the pixel grid (up to half a pixel per axis) on top of the
  // detector's own ~0.4 px scatter on these large tags.
  const TargetModel target = PaperTarget();
  PanelRenderOptions options;
  options.exact_edges = false;
  options.caption = false;
  const GrayImage image = RenderPanel(target, 2, 150, options);
  EXPECT_TRUE(std::all_of(image.pixels.begin(), image.pixels.end(),
                          [](std::uint8_t p) { return p == 0 || p == 255; }));
  EXPECT_LT(MaxCornerError(Detect(AsMat(image), 2.0f), 2, 150), 0.5 * std::sqrt(2.0) + 0.45);
}

TEST(RenderPanel, PageWarpedIntoAnObliqueCameraView) {
  // A 640x480 camera (fx = 790) 0.7 m from the panel, 30 degrees off its
  // normal: the page is mapped through the plane homography, supersampled 4x
  // and area-averaged down so the view is antialiased like a real lens.
  const TargetModel target = PaperTarget();
  const int panel = 3;
  const double dpi = 200;
  const GrayImage page = RenderPanel(target, panel, dpi);
  const double px_per_m = dpi / kMetresPerInch;

  const double angle = 30.0 * std::numbers::pi / 180.0;
  Eigen::Matrix3d R_cam_panel;  // camera x right, y down, z forward; panel y up
  R_cam_panel =
      Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Vector3d t_cam_panel(0.0, 0.0, 0.7);
  Eigen::Matrix3d K;
  K << 790, 0, 319.5, 0, 790, 239.5, 0, 0, 1;
  // Page pixel (OpenCV) -> panel (x, y, 1).
  Eigen::Matrix3d page_to_panel;
  page_to_panel << 1 / px_per_m, 0, 0.5 / px_per_m - 0.2159 / 2, 0, -1 / px_per_m,
      0.2794 / 2 - 0.5 / px_per_m, 0, 0, 1;
  Eigen::Matrix3d panel_to_cam;
  panel_to_cam.col(0) = R_cam_panel.col(0);
  panel_to_cam.col(1) = R_cam_panel.col(1);
  panel_to_cam.col(2) = t_cam_panel;
  const int s = 4;
  // Camera pixel (OpenCV) -> supersampled pixel: x_s = s x + (s - 1) / 2.
  Eigen::Matrix3d to_super;
  to_super << s, 0, (s - 1) / 2.0, 0, s, (s - 1) / 2.0, 0, 0, 1;
  const Eigen::Matrix3d H = to_super * K * panel_to_cam * page_to_panel;
  cv::Mat H_cv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H_cv.at<double>(r, c) = H(r, c);
  cv::Mat super, view;
  cv::warpPerspective(AsMat(page), super, H_cv, cv::Size(640 * s, 480 * s), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(128));
  cv::resize(super, view, cv::Size(640, 480), 0, 0, cv::INTER_AREA);

  const Detections found = Detect(view, 1.0f);
  std::vector<int> ids;
  for (const auto& [id, corners] : found) ids.push_back(id);
  std::vector<int> expected;
  for (int i = 0; i < 9; ++i) expected.push_back(9 * panel + i);
  ASSERT_EQ(ids, expected);
  double worst = 0;
  for (int i = 0; i < 9; ++i) {
    const auto truth_page = TrueCorners(i, dpi);
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d q = K * panel_to_cam * page_to_panel * truth_page[c].homogeneous();
      worst = std::max(worst, (found.at(9 * panel + i)[c] - q.hnormalized()).norm());
    }
  }
  EXPECT_LT(worst, 0.5);
  RecordProperty("max_corner_error_px_warped", std::to_string(worst));
}

TEST(RenderPanel, RejectsBadArguments) {
  const TargetModel target = PaperTarget();
  EXPECT_THROW(RenderPanel(target, 6, 300), std::invalid_argument);
  EXPECT_THROW(RenderPanel(target, -1, 300), std::invalid_argument);
  EXPECT_THROW(RenderPanel(target, 0, 0), std::invalid_argument);
  EXPECT_THROW(RenderPanel(target, 0, 1e6), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
