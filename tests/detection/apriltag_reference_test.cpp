// The wrapper against libapriltag's own regression data and a real camera
// image: with all default parameters the detections equal the upstream
// v3.4.1/v3.4.2 reference (same count, every corner within 0.1 px once the
// reference is moved from AprilTag's pixel convention to OpenCV's), and the
// duckietown test image's five tags are found.

#include <apriltag/common/image_u8.h>
#include <apriltag/common/pjpeg.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "camnet/detection/tag_detector.h"
#include "detection/synthetic_tags.h"
#include "test_support.h"

namespace camnet {
namespace {

constexpr const char* kImages[] = {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c",
                                   "34139872896_defdb2f8d9_c"};

// A reference line "id, (x0 y0), (x1 y1), (x2 y2), (x3 y3)" in AprilTag pixels
// (pixel centres at +0.5), converted here, independently of the detector's own
// conversion, to OpenCV pixels.
std::vector<TagDetection> ReadReference(const std::filesystem::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in) << file;
  std::vector<TagDetection> tags;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    TagDetection tag;
    double p[4][2];
    const int n =
        std::sscanf(line.c_str(), "%i, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &tag.tag_id,
                    &p[0][0], &p[0][1], &p[1][0], &p[1][1], &p[2][0], &p[2][1], &p[3][0], &p[3][1]);
    EXPECT_EQ(n, 9) << line;
    for (int k = 0; k < 4; ++k) tag.corners[k] = Eigen::Vector2d(p[k][0] - 0.5, p[k][1] - 0.5);
    tags.push_back(tag);
  }
  return tags;
}

double MaxCornerDistance(const TagDetection& a, const TagDetection& b) {
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, (a.corners[k] - b.corners[k]).norm());
  return worst;
}

// Pairs every reference tag with the unused detection of the same id closest
// to it (all ids in this data are 0, so ids alone cannot pair them) and
// returns the largest corner distance over all pairs (infinity if a reference
// tag has no partner).
double WorstMatch(const std::vector<TagDetection>& reference,
                  const std::vector<TagDetection>& detected) {
  std::vector<bool> used(detected.size(), false);
  double worst = 0.0;
  for (const TagDetection& ref : reference) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = detected.size();
    for (std::size_t i = 0; i < detected.size(); ++i) {
      if (used[i] || detected[i].tag_id != ref.tag_id) continue;
      const double d = MaxCornerDistance(ref, detected[i]);
      if (d < best) best = d, best_index = i;
    }
    if (best_index < detected.size()) used[best_index] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

// Decodes like the upstream test: libapriltag's pjpeg, luma plane only.
struct PjpegImage {
  explicit PjpegImage(const std::filesystem::path& file) {
    int error = 0;
    jpeg = pjpeg_create_from_file(file.c_str(), 0, &error);
    if (jpeg != nullptr) image = pjpeg_to_u8_baseline(jpeg);
  }
  ~PjpegImage() {
    if (image != nullptr) image_u8_destroy(image);
    if (jpeg != nullptr) pjpeg_destroy(jpeg);
  }
  GrayImageView View() const {
    return GrayImageView{image->width, image->height, image->stride, image->buf};
  }
  pjpeg_t* jpeg = nullptr;
  image_u8_t* image = nullptr;
};

TEST(AprilTagReference, DefaultParametersMatchUpstreamReference) {
  CAMNET_REQUIRE_SHARED_DATA("apriltag_test");
  const auto dir = shared_data_dir / "apriltag_test";
  // libapriltag's defaults, its corners as they are (camnet's subpixel_edges re-measures them).
  DetectorOptions options;
  options.subpixel_edges = false;
  TagDetector detector(options);
  for (const char* name : kImages) {
    const PjpegImage jpeg(dir / (std::string(name) + ".jpg"));
    ASSERT_NE(jpeg.image, nullptr) << name;
    const auto reference =
        ReadReference(dir / "ref_v3.4.1_v3.4.2_default_params" / (std::string(name) + ".txt"));
    const auto detected = detector.DetectAll(jpeg.View());
    ASSERT_EQ(detected.size(), reference.size()) << name;
    const double worst = WorstMatch(reference, detected);
    EXPECT_LT(worst, 0.1) << name;
    std::printf("[ pjpeg luma ] %s: %zu detections, max corner difference %.5f px\n", name,
                detected.size(), worst);
  }
}

// Not a pass/fail of the wrapper: measures how much decoding with OpenCV
// (libjpeg, IMREAD_GRAYSCALE) instead of pjpeg moves the result. The bound is
// the README's suggested tolerance for another decoder.
TEST(AprilTagReference, OpenCvDecodeStaysClose) {
  CAMNET_REQUIRE_SHARED_DATA("apriltag_test");
  const auto dir = shared_data_dir / "apriltag_test";
  DetectorOptions options;
  options.subpixel_edges = false;
  TagDetector detector(options);
  for (const char* name : kImages) {
    const GrayImage image = LoadGrayImage(dir / (std::string(name) + ".jpg"));
    const auto reference =
        ReadReference(dir / "ref_v3.4.1_v3.4.2_default_params" / (std::string(name) + ".txt"));
    const auto detected = detector.DetectAll(ViewOf(image));
    const double worst = WorstMatch(reference, detected);
    std::printf(
        "[ OpenCV gray ] %s: %zu detections (reference %zu), max corner difference %.5f px\n", name,
        detected.size(), reference.size(), worst);
    EXPECT_EQ(detected.size(), reference.size()) << name;
    EXPECT_LT(worst, 0.25) << name;
  }
}

// Real photos have no corner truth, but a corner measurement should not depend on how the quads
// were found. libapriltag's corners move by up to 1.8 px between quad_decimate 2 and 1 on these
// (15-45 px tags, JPEG); the re-measured edges (subpixel_edges, the default) by under 0.3 px.
TEST(AprilTagReference, SubpixelEdgesDoNotDependOnTheQuadSearch) {
  CAMNET_REQUIRE_SHARED_DATA("apriltag_test");
  const auto dir = shared_data_dir / "apriltag_test";
  double worst_libapriltag = 0.0, worst_subpixel = 0.0;
  for (const char* name : kImages) {
    const GrayImage image = LoadGrayImage(dir / (std::string(name) + ".jpg"));
    const auto detect = [&](double quad_decimate, bool subpixel_edges) {
      DetectorOptions options;
      options.quad_decimate = quad_decimate;
      options.subpixel_edges = subpixel_edges;
      return TagDetector(options).DetectAll(ViewOf(image));
    };
    const auto lib_coarse = detect(2.0, false), lib_fine = detect(1.0, false);
    const auto sub_coarse = detect(2.0, true), sub_fine = detect(1.0, true);
    ASSERT_EQ(sub_coarse.size(), lib_coarse.size()) << name;  // same tags found
    worst_libapriltag = std::max(worst_libapriltag, WorstMatch(lib_coarse, lib_fine));
    worst_subpixel = std::max(worst_subpixel, WorstMatch(sub_coarse, sub_fine));
  }
  std::printf(
      "[ decimate 2 vs 1 ] worst corner change: libapriltag %.3f px, subpixel edges %.3f px\n",
      worst_libapriltag, worst_subpixel);
  EXPECT_GT(worst_libapriltag, 1.0);
  EXPECT_LT(worst_subpixel, 0.3);
}

// Three of the five tags are under 20 px across; like the upstream
// dt-apriltags test, search at full resolution (quad_decimate 1).
TEST(DuckietownImage, FindsTheListedIds) {
  CAMNET_REQUIRE_SHARED_DATA("real_apriltag/duckietown");
  const GrayImage image =
      LoadGrayImage(shared_data_dir / "real_apriltag/duckietown/test_image.png");
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 480);
  DetectorOptions options;
  options.quad_decimate = 1.0;
  TagDetector detector(options);
  const DetectionResult result = detector.Detect(ViewOf(image), 3, 42, nullptr);
  std::set<int> ids;
  for (const TagObservation& tag : result.observation.tags) ids.insert(tag.tag_id);
  EXPECT_EQ(ids, (std::set<int>{60, 82, 318, 328, 387}));
  EXPECT_EQ(result.observation.cam, 3);
  EXPECT_EQ(result.observation.t_ns, 42);
  EXPECT_EQ(result.num_not_on_target, 0);
  EXPECT_TRUE(result.duplicate_ids.empty());
}

// detections_apriltag330_computed_here.txt was made with libapriltag 3.3.0 at
// quad_decimate 1, refine_edges 1 from a 0.299/0.587/0.114 grey conversion, in
// AprilTag pixels: the same settings here must give those corners minus 0.5 px.
TEST(DuckietownImage, FullResolutionCornersMatchIndependentRun) {
  CAMNET_REQUIRE_SHARED_DATA("real_apriltag/duckietown");
  const auto dir = shared_data_dir / "real_apriltag/duckietown";
  std::ifstream in(dir / "detections_apriltag330_computed_here.txt");
  ASSERT_TRUE(in);
  std::vector<TagDetection> reference;
  std::string line;
  while (std::getline(in, line)) {
    // The file lists test_image.png first, then the rotation image.
    if (line.rfind("# test_image_rotation", 0) == 0) break;
    if (line.empty() || line[0] == '#') continue;
    TagDetection tag;
    double p[4][2];
    const auto at = line.find("p=(");
    ASSERT_NE(at, std::string::npos) << line;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d", &tag.tag_id), 1);
    ASSERT_EQ(std::sscanf(line.c_str() + at, "p=(%lf %lf)(%lf %lf)(%lf %lf)(%lf %lf)", &p[0][0],
                          &p[0][1], &p[1][0], &p[1][1], &p[2][0], &p[2][1], &p[3][0], &p[3][1]),
              8)
        << line;
    for (int k = 0; k < 4; ++k) tag.corners[k] = Eigen::Vector2d(p[k][0] - 0.5, p[k][1] - 0.5);
    reference.push_back(tag);
  }
  ASSERT_EQ(reference.size(), 5u);

  // The same grey image as that run: round(0.299 R + 0.587 G + 0.114 B).
  const cv::Mat bgr = cv::imread((dir / "test_image.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  cv::Mat grey(bgr.rows, bgr.cols, CV_8UC1);
  for (int r = 0; r < bgr.rows; ++r) {
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      grey.at<std::uint8_t>(r, c) =
          static_cast<std::uint8_t>(std::lround(0.299 * p[2] + 0.587 * p[1] + 0.114 * p[0]));
    }
  }
  DetectorOptions options;
  options.quad_decimate = 1.0;
  options.subpixel_edges = false;  // the reference is libapriltag's own output
  TagDetector detector(options);
  const auto detected = detector.DetectAll(testing::ViewOfMat(grey));
  ASSERT_EQ(detected.size(), reference.size());
  const double worst = WorstMatch(reference, detected);
  std::printf("[ duckietown ] decimate 1: max corner difference %.5f px\n", worst);
  // The file keeps 3 decimals.
  EXPECT_LT(worst, 0.002);

  // OpenCV's own grey conversion (fixed-point weights) moves corners a little.
  const GrayImage opencv_grey = LoadGrayImage(dir / "test_image.png");
  const auto detected_cv = detector.DetectAll(ViewOf(opencv_grey));
  ASSERT_EQ(detected_cv.size(), reference.size());
  const double worst_cv = WorstMatch(reference, detected_cv);
  std::printf("[ duckietown ] decimate 1, OpenCV grey: max corner difference %.5f px\n", worst_cv);
  EXPECT_LT(worst_cv, 0.25);
}

}  // namespace
}  // namespace camnet
