// TagDetector on images whose true corners are known from pixel geometry:
// the OpenCV pixel convention and AprilTag corner order, filtering to the
// target (non-target ids dropped and counted, duplicated ids reported and
// dropped), and the edges: bad views, tiny and empty images.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "camnet/detection/tag_detector.h"
#include "detection/synthetic_tags.h"
#include "test_support.h"
#include "thread_starvation.h"

namespace camnet {
namespace {

using testing::MakeTarget;
using testing::PlacedTag;
using testing::RenderTags;
using testing::TrueCorners;
using testing::ViewOfMat;

// libapriltag 3.3's refine_edges (on by default) pulls corners 0.05-0.12 px
// toward the image origin and leaves up to ~0.3 px of error on clean renders
// (upstream issue #334, fixed only in 3.4.3; measured below). Tests that do
// not study that effect allow for it; a missing or doubled 0.5 px convention
// shift would still be 0.7 px off.
constexpr double kRefinedCornerTolerance = 0.35;

double MaxCornerError(const std::array<Eigen::Vector2d, 4>& found,
                      const std::array<Eigen::Vector2d, 4>& truth) {
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, (found[k] - truth[k]).norm());
  return worst;
}

struct CornerErrors {
  int num_found = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();  // over all corners, px
  double worst = 0.0;                              // px
};

// One tag at each of the 16 quarter-pixel offsets, detected with `options`;
// the true corners follow from where it was drawn.
CornerErrors MeasureCornerErrors(const DetectorOptions& options, int module_px, double blur_sigma) {
  TagDetector detector(options);
  CornerErrors errors;
  int num_corners = 0;
  for (int i = 0; i < 16; ++i) {
    const PlacedTag placed{17, 30 + 0.25 * (i % 4), 30 + 0.25 * (i / 4), module_px};
    const int side = 60 + 10 * module_px;
    const cv::Mat image = RenderTags(side, side, {placed}, 4, blur_sigma);
    const auto tags = detector.DetectAll(ViewOfMat(image));
    if (tags.size() != 1 || tags[0].tag_id != placed.id) continue;
    ++errors.num_found;
    const auto truth = TrueCorners(placed);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d e = tags[0].corners[k] - truth[k];
      errors.mean += e;
      errors.worst = std::max(errors.worst, e.norm());
      ++num_corners;
    }
  }
  if (num_corners > 0) errors.mean /= num_corners;
  return errors;
}

// Without edge refinement, libapriltag's corners come from lines fitted to
// the segmentation boundary: quantized to the pixel grid (up to ~0.7 px off
// for one placement) but unbiased, so over all quarter-pixel placements their
// mean error is zero exactly when the pixel convention is right.
TEST(TagDetector, UnrefinedCornersAreUnbiasedInOpenCvPixels) {
  DetectorOptions options;
  options.quad_decimate = 1.0;
  options.refine_edges = false;
  options.subpixel_edges = false;
  for (const double blur : {0.0, 0.8}) {
    for (const int module_px : {4, 6, 10}) {
      const CornerErrors errors = MeasureCornerErrors(options, module_px, blur);
      std::printf(
          "[ synthetic ] no refine, blur %.1f, %2d px modules: mean (%+.4f, %+.4f) px, "
          "worst %.3f px\n",
          blur, module_px, errors.mean.x(), errors.mean.y(), errors.worst);
      ASSERT_EQ(errors.num_found, 16);
      EXPECT_LT(errors.mean.norm(), 0.01) << "blur " << blur << " module " << module_px;
      EXPECT_LT(errors.worst, 0.8);
    }
  }
}

// With the default refinement (and both decimations) the corners are sharper
// per placement but carry libapriltag 3.3's small bias toward the origin.
TEST(TagDetector, RefinedCornersCarryOnlyLibapriltagsSmallBias) {
  for (const double decimate : {1.0, 2.0}) {
    DetectorOptions options;
    options.quad_decimate = decimate;
    options.subpixel_edges = false;
    for (const int module_px : {4, 6, 10}) {
      const CornerErrors errors = MeasureCornerErrors(options, module_px, 0.8);
      std::printf(
          "[ synthetic ] refine, decimate %.0f, blur 0.8, %2d px modules: mean (%+.4f, "
          "%+.4f) px, worst %.3f px\n",
          decimate, module_px, errors.mean.x(), errors.mean.y(), errors.worst);
      ASSERT_EQ(errors.num_found, 16);
      EXPECT_LT(errors.mean.norm(), 0.15) << "decimate " << decimate << " module " << module_px;
      EXPECT_LE(errors.mean.x(), 0.0);
      EXPECT_LE(errors.mean.y(), 0.0);
      EXPECT_LT(errors.worst, kRefinedCornerTolerance);
    }
  }
}

// camnet's re-measured edges (the default): unbiased to a few hundredths of a pixel at every
// quarter-pixel placement down to 2 px modules (a 16 px black square), where libapriltag's
// refinement reaches past the black border. On these axis-aligned tags each edge keeps the
// linear-interpolation error of its sub-pixel phase (up to ~0.08 px, zero on average; tilted
// edges average it along the line); a blur of 0.8 px over a 3 px border leaves ~0.03 px.
TEST(TagDetector, SubpixelEdgesAreUnbiasedAndSharp) {
  DetectorOptions options;
  options.quad_decimate = 1.0;
  for (const double blur : {0.0, 0.8}) {
    for (const int module_px : {2, 3, 4, 6, 10}) {
      const CornerErrors errors = MeasureCornerErrors(options, module_px, blur);
      std::printf(
          "[ synthetic ] subpixel edges, blur %.1f, %2d px modules: mean (%+.4f, %+.4f) px, "
          "worst %.3f px\n",
          blur, module_px, errors.mean.x(), errors.mean.y(), errors.worst);
      ASSERT_EQ(errors.num_found, 16);
      EXPECT_LT(errors.mean.norm(), 0.035) << "blur " << blur << " module " << module_px;
      EXPECT_LT(errors.worst, module_px == 2 ? 0.25 : 0.125)
          << "blur " << blur << " module " << module_px;
    }
  }
}

// Several tags in one image come back in AprilTag corner order with their
// homography centre at the square's centre.
TEST(TagDetector, SeveralTagsKeepAprilTagCornerOrder) {
  std::mt19937_64 rng(20240613);
  std::uniform_int_distribution<int> quarter(0, 3);
  std::vector<PlacedTag> placed;
  for (int k = 0; k < 6; ++k) {
    const double left = 20 + 100 * (k % 3) + 0.25 * quarter(rng);
    const double top = 30 + 110 * (k / 3) + 0.25 * quarter(rng);
    placed.push_back(PlacedTag{k * 7 + 1, left, top, 6});
  }
  const cv::Mat image = RenderTags(320, 260, placed, 4, 0.8);
  TagDetector detector;
  const auto tags = detector.DetectAll(ViewOfMat(image));
  ASSERT_EQ(tags.size(), placed.size());
  for (const PlacedTag& truth : placed) {
    const auto it = std::find_if(tags.begin(), tags.end(),
                                 [&](const TagDetection& t) { return t.tag_id == truth.id; });
    ASSERT_NE(it, tags.end()) << "id " << truth.id;
    const auto corners = TrueCorners(truth);
    EXPECT_LT(MaxCornerError(it->corners, corners), kRefinedCornerTolerance) << "id " << truth.id;
    EXPECT_LT((it->center - (corners[0] + corners[2]) / 2).norm(), kRefinedCornerTolerance);
    EXPECT_EQ(it->hamming, 0);
    EXPECT_GT(it->decision_margin, 50.0);
  }
  for (std::size_t i = 1; i < tags.size(); ++i) EXPECT_LT(tags[i - 1].tag_id, tags[i].tag_id);
}

// A tag turned by 90 degrees keeps its own corner labels: p0 follows the
// tag's bottom-left corner, wherever it lands in the image.
TEST(TagDetector, CornerOrderFollowsTheTagWhenRotated) {
  const PlacedTag placed{5, 30, 30, 6};
  const cv::Mat upright = RenderTags(120, 120, {placed}, 4, 0.8);
  cv::Mat turned;  // 90 degrees clockwise: pixel (u, v) -> (119 - v, u)
  cv::rotate(upright, turned, cv::ROTATE_90_CLOCKWISE);
  TagDetector detector;
  const auto tags = detector.DetectAll(ViewOfMat(turned));
  ASSERT_EQ(tags.size(), 1u);
  const auto truth = TrueCorners(placed);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d expected(119.0 - truth[k].y(), truth[k].x());
    EXPECT_LT((tags[0].corners[k] - expected).norm(), kRefinedCornerTolerance) << "corner " << k;
  }
}

TEST(TagDetector, DropsAndCountsTagsNotOnTheTarget) {
  const cv::Mat image =
      RenderTags(400, 120, {{10, 10, 20, 6}, {11, 110, 20, 6}, {12, 210, 20, 6}, {13, 310, 20, 6}});
  const TargetModel target = MakeTarget({11, 13, 40});
  TagDetector detector;
  const DetectionResult result = detector.Detect(ViewOfMat(image), 2, 1000, &target);
  EXPECT_EQ(result.num_decoded, 4);
  EXPECT_EQ(result.num_not_on_target, 2);
  ASSERT_EQ(result.observation.tags.size(), 2u);
  EXPECT_EQ(result.observation.tags[0].tag_id, 11);
  EXPECT_EQ(result.observation.tags[1].tag_id, 13);
  EXPECT_LT(MaxCornerError(result.observation.tags[0].corners, TrueCorners({11, 110, 20, 6})),
            kRefinedCornerTolerance);
  EXPECT_TRUE(result.duplicate_ids.empty());
  EXPECT_EQ(result.num_duplicates_dropped, 0);
}

// Two copies of id 3 cannot both be the target's tag 3: both are dropped and
// the id is reported; the unique id 4 is kept.
TEST(TagDetector, ReportsAndDropsADuplicatedId) {
  const cv::Mat image = RenderTags(320, 120, {{3, 10, 20, 6}, {4, 110, 20, 6}, {3, 210, 20, 6}});
  const TargetModel target = MakeTarget({3, 4});
  TagDetector detector;
  const DetectionResult result = detector.Detect(ViewOfMat(image), 0, 0, &target);
  EXPECT_EQ(result.num_decoded, 3);
  EXPECT_EQ(result.duplicate_ids, std::vector<int>{3});
  EXPECT_EQ(result.num_duplicates_dropped, 2);
  ASSERT_EQ(result.observation.tags.size(), 1u);
  EXPECT_EQ(result.observation.tags[0].tag_id, 4);
}

TEST(TagDetector, DuckietownNonTargetIdsAreDroppedAndCounted) {
  CAMNET_REQUIRE_SHARED_DATA("real_apriltag/duckietown");
  const GrayImage image =
      LoadGrayImage(shared_data_dir / "real_apriltag/duckietown/test_image.png");
  const TargetModel target = MakeTarget({60, 82});
  DetectorOptions options;
  options.quad_decimate = 1.0;  // tags 60 and 82 are under 20 px
  TagDetector detector(options);
  const DetectionResult result = detector.Detect(ViewOf(image), 0, 0, &target);
  ASSERT_EQ(result.observation.tags.size(), 2u);
  EXPECT_EQ(result.observation.tags[0].tag_id, 60);
  EXPECT_EQ(result.observation.tags[1].tag_id, 82);
  EXPECT_EQ(result.num_not_on_target, 3);  // 318, 328, 387
}

// The upstream test photos show many tags, all id 0: on a target holding id
// 0 every copy is a duplicate.
TEST(TagDetector, RealPhotoWithRepeatedIdReportsIt) {
  CAMNET_REQUIRE_SHARED_DATA("apriltag_test");
  const GrayImage image =
      LoadGrayImage(shared_data_dir / "apriltag_test/34085369442_304b6bafd9_c.jpg");
  const TargetModel target = MakeTarget({0, 1});
  TagDetector detector;
  const DetectionResult result = detector.Detect(ViewOf(image), 0, 0, &target);
  ASSERT_GT(result.num_decoded, 1);
  EXPECT_EQ(result.duplicate_ids, std::vector<int>{0});
  EXPECT_EQ(result.num_duplicates_dropped, result.num_decoded);
  EXPECT_TRUE(result.observation.tags.empty());
}

TEST(SelectTargetTags, FiltersMarginThenTargetThenDuplicates) {
  auto tag = [](int id, double margin) {
    TagDetection t;
    t.tag_id = id;
    t.decision_margin = margin;
    for (int k = 0; k < 4; ++k) t.corners[k] = Eigen::Vector2d(id + k, margin);
    return t;
  };
  // id 7 twice, one copy weak: the weak one goes first, so 7 is not a duplicate.
  // id 9 twice, both strong: reported. id 50 is not on the target.
  const std::vector<TagDetection> decoded = {tag(7, 80), tag(7, 5),   tag(9, 60),
                                             tag(9, 70), tag(50, 90), tag(2, 40)};
  const TargetModel target = MakeTarget({2, 7, 9});
  const DetectionResult result = SelectTargetTags(decoded, 4, 77, &target, 10.0);
  EXPECT_EQ(result.observation.cam, 4);
  EXPECT_EQ(result.observation.t_ns, 77);
  EXPECT_EQ(result.num_decoded, 6);
  EXPECT_EQ(result.num_low_margin, 1);
  EXPECT_EQ(result.num_not_on_target, 1);
  EXPECT_EQ(result.duplicate_ids, std::vector<int>{9});
  EXPECT_EQ(result.num_duplicates_dropped, 2);
  ASSERT_EQ(result.observation.tags.size(), 2u);
  EXPECT_EQ(result.observation.tags[0].tag_id, 2);
  EXPECT_EQ(result.observation.tags[1].tag_id, 7);
  EXPECT_EQ(result.observation.tags[1].corners[0], Eigen::Vector2d(7, 80));  // the strong copy

  // Without a target every id counts; duplicates are still refused.
  const DetectionResult any = SelectTargetTags(decoded, 0, 0, nullptr, 0.0);
  EXPECT_EQ(any.num_not_on_target, 0);
  EXPECT_EQ(any.duplicate_ids, (std::vector<int>{7, 9}));
  ASSERT_EQ(any.observation.tags.size(), 2u);
  EXPECT_EQ(any.observation.tags[0].tag_id, 2);
  EXPECT_EQ(any.observation.tags[1].tag_id, 50);
}

TEST(TagDetector, MinDecisionMarginDropsWeakDecodes) {
  const cv::Mat image = RenderTags(120, 120, {{8, 30, 30, 6}});
  DetectorOptions options;
  options.min_decision_margin = 1000.0;  // above any 8-bit image's margin
  TagDetector detector(options);
  const DetectionResult result = detector.Detect(ViewOfMat(image), 0, 0, nullptr);
  EXPECT_EQ(result.num_decoded, 1);
  EXPECT_EQ(result.num_low_margin, 1);
  EXPECT_TRUE(result.observation.tags.empty());
}

TEST(TagDetector, RowPaddingIsHonoured) {
  const cv::Mat image = RenderTags(150, 120, {{21, 40, 30, 6}});
  // The same pixels inside a wider buffer: only stride tells rows apart.
  cv::Mat padded(image.rows, image.cols + 37, CV_8UC1, cv::Scalar(0));
  image.copyTo(padded(cv::Rect(0, 0, image.cols, image.rows)));
  const GrayImageView view{image.cols, image.rows, static_cast<int>(padded.step[0]),
                           padded.ptr<std::uint8_t>()};
  TagDetector detector;
  const auto tags = detector.DetectAll(view);
  ASSERT_EQ(tags.size(), 1u);
  EXPECT_LT(MaxCornerError(tags[0].corners, TrueCorners({21, 40, 30, 6})), kRefinedCornerTolerance);
}

TEST(TagDetector, SeveralInternalThreadsGiveTheSameTags) {
  const cv::Mat image =
      RenderTags(400, 300, {{1, 10, 10, 5}, {2, 150, 10, 5}, {3, 10, 150, 5}, {4, 250, 200, 5}});
  TagDetector single;
  DetectorOptions options;
  options.nthreads = 2;
  TagDetector threaded(options);
  const auto a = single.DetectAll(ViewOfMat(image));
  const auto b = threaded.DetectAll(ViewOfMat(image));
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].tag_id, b[i].tag_id);
    EXPECT_EQ(MaxCornerError(a[i].corners, b[i].corners), 0.0);
  }
}

// libapriltag 3.3 answers "no tags" when it cannot start its worker threads; the wrapper must
// report that as an error (a detect run would otherwise replace detections.csv with nothing).
TEST(TagDetector, ThreadsLibapriltagCannotStartAreAnErrorNotNoTags) {
  if (!testing::kCanStarveThreads) GTEST_SKIP() << "address-space caps do not work under ASan";
  const cv::Mat image = RenderTags(400, 300, {{1, 10, 10, 5}, {2, 150, 10, 5}});
  DetectorOptions options;
  options.nthreads = 200;
  TagDetector threaded(options);
  bool threw = false;
  {
    testing::ThreadStarvation starve;
    ASSERT_TRUE(starve.active());
    try {
      threaded.DetectAll(ViewOfMat(image));
    } catch (const std::runtime_error& e) {
      threw = true;
      EXPECT_NE(std::string(e.what()).find("could not start its 200 worker threads"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(threw);
}

TEST(DetectorOptions, ThreadCountIsCapped) {
  DetectorOptions options;
  options.nthreads = 256;
  EXPECT_NO_THROW(options.Validate());
  options.nthreads = 257;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options.nthreads = 0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

// libapriltag 3.3 itself crashes on images a few pixels across; the wrapper
// must return nothing for them instead, at every decimation.
TEST(TagDetector, BlankTinyAndThinImagesGiveNothing) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> level(0, 255);
  for (const double decimate : {1.0, 1.5, 2.0, 3.0, 4.0}) {
    DetectorOptions options;
    options.quad_decimate = decimate;
    TagDetector detector(options);
    for (int width = 1; width <= 24; ++width) {
      for (const int height : {1, 2, 3, 4, 5, 6, 8, 9, 11, 13, 17, 24}) {
        cv::Mat noise(height, width, CV_8UC1);
        for (int r = 0; r < height; ++r)
          for (int c = 0; c < width; ++c) noise.at<std::uint8_t>(r, c) = level(rng);
        EXPECT_TRUE(detector.DetectAll(ViewOfMat(noise)).empty()) << width << "x" << height;
        const cv::Mat noise_t = noise.t();
        EXPECT_TRUE(detector.DetectAll(ViewOfMat(noise_t)).empty()) << height << "x" << width;
      }
    }
    const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
    EXPECT_TRUE(detector.DetectAll(ViewOfMat(blank)).empty());
  }
}

// At quad_decimate 1 with a blur, libapriltag 3.3 blurs its input in place;
// the caller's image must come back unchanged and give the same tags as
// a private copy would.
TEST(TagDetector, NeverModifiesTheCallersImage) {
  const cv::Mat original = RenderTags(150, 150, {{9, 40, 40, 6}}, 1);
  for (const double decimate : {1.0, 2.0}) {
    DetectorOptions options;
    options.quad_decimate = decimate;
    options.quad_sigma = 0.8;
    TagDetector detector(options);
    cv::Mat image = original.clone();
    const auto first = detector.DetectAll(ViewOfMat(image));
    EXPECT_EQ(cv::countNonZero(image != original), 0) << "decimate " << decimate;
    const auto second = detector.DetectAll(ViewOfMat(image));
    ASSERT_EQ(first.size(), 1u);
    ASSERT_EQ(second.size(), 1u);
    EXPECT_EQ(MaxCornerError(first[0].corners, second[0].corners), 0.0);
    EXPECT_LT(MaxCornerError(first[0].corners, TrueCorners({9, 40, 40, 6})),
              kRefinedCornerTolerance);
  }
}

TEST(TagDetector, RejectsUnusableViewsAndAMismatchedTarget) {
  TagDetector detector;
  const std::vector<std::uint8_t> pixels(100, 0);
  EXPECT_THROW(detector.DetectAll(GrayImageView{10, 10, 10, nullptr}), std::invalid_argument);
  EXPECT_THROW(detector.DetectAll(GrayImageView{0, 10, 10, pixels.data()}), std::invalid_argument);
  EXPECT_THROW(detector.DetectAll(GrayImageView{10, -1, 10, pixels.data()}), std::invalid_argument);
  EXPECT_THROW(detector.DetectAll(GrayImageView{10, 10, 9, pixels.data()}), std::invalid_argument);

  DetectorOptions options;
  options.family = "tag25h9";
  TagDetector other_family(options);
  const TargetModel target = MakeTarget({1});
  EXPECT_THROW(other_family.Detect(GrayImageView{10, 10, 10, pixels.data()}, 0, 0, &target),
               std::invalid_argument);

  options = DetectorOptions();
  options.quad_decimate = 0.0;
  EXPECT_THROW(TagDetector{options}, std::invalid_argument);
}

TEST(TagDetector, MovedDetectorStillWorks) {
  const cv::Mat image = RenderTags(120, 120, {{30, 30, 30, 6}});
  TagDetector first;
  TagDetector second = std::move(first);
  EXPECT_EQ(second.DetectAll(ViewOfMat(image)).size(), 1u);
  EXPECT_EQ(second.options().family, "tag36h11");
}

}  // namespace
}  // namespace camnet
