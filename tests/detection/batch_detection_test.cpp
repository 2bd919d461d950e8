// DetectImageFiles: the same results as one detector image by image, in job
// order, whatever the number of workers; progress reports; errors surface.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "camnet/detection/batch_detection.h"
#include "detection/synthetic_tags.h"

namespace camnet {
namespace {

using testing::MakeTarget;
using testing::PlacedTag;
using testing::RenderTags;

class BatchDetectionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("camnet_batch_detection_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    // 12 images over 2 cameras with 1-3 tags each, ids 0..5 (target holds 0..3),
    // one image showing id 2 twice.
    std::mt19937_64 rng(99);
    std::uniform_int_distribution<int> id(0, 5);
    std::uniform_int_distribution<int> count(1, 3);
    for (int i = 0; i < 12; ++i) {
      std::vector<PlacedTag> tags;
      const int n = count(rng);
      for (int k = 0; k < n; ++k) tags.push_back(PlacedTag{id(rng), 10.0 + 100 * k, 40.0, 5});
      if (i == 5) tags = {{2, 10, 40, 5}, {2, 110, 40, 5}, {1, 210, 40, 5}};
      const auto file = dir_ / ("img" + std::to_string(i) + ".png");
      ASSERT_TRUE(cv::imwrite(file.string(), RenderTags(320, 140, tags)));
      // Times deliberately out of order across cameras.
      jobs_.push_back(ImageJob{i % 2, 1000 * (12 - i) + (i % 2) * 1500, file});
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
  std::vector<ImageJob> jobs_;
};

void ExpectSameResult(const DetectionResult& a, const DetectionResult& b) {
  EXPECT_EQ(a.observation.cam, b.observation.cam);
  EXPECT_EQ(a.observation.t_ns, b.observation.t_ns);
  EXPECT_EQ(a.num_decoded, b.num_decoded);
  EXPECT_EQ(a.num_not_on_target, b.num_not_on_target);
  EXPECT_EQ(a.duplicate_ids, b.duplicate_ids);
  ASSERT_EQ(a.observation.tags.size(), b.observation.tags.size());
  for (std::size_t k = 0; k < a.observation.tags.size(); ++k) {
    EXPECT_EQ(a.observation.tags[k].tag_id, b.observation.tags[k].tag_id);
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(a.observation.tags[k].corners[c], b.observation.tags[k].corners[c]);
    }
  }
}

TEST_F(BatchDetectionTest, MatchesOneDetectorImageByImageForAnyWorkerCount) {
  const TargetModel target = MakeTarget({0, 1, 2, 3});
  const DetectorOptions options;
  TagDetector detector(options);
  std::vector<DetectionResult> expected;
  for (const ImageJob& job : jobs_) {
    const GrayImage image = LoadGrayImage(job.file);
    expected.push_back(detector.Detect(ViewOf(image), job.cam, job.t_ns, &target));
  }
  for (const int workers : {1, 2, 3, 40}) {
    const auto results = DetectImageFiles(jobs_, options, &target, workers);
    ASSERT_EQ(results.size(), jobs_.size()) << workers;
    for (std::size_t i = 0; i < results.size(); ++i) ExpectSameResult(results[i], expected[i]);
  }
  EXPECT_EQ(expected[5].duplicate_ids, std::vector<int>{2});
}

TEST_F(BatchDetectionTest, TotalsAddUpThePerImageCounts) {
  const TargetModel target = MakeTarget({0, 1, 2, 3});
  const auto results = DetectImageFiles(jobs_, DetectorOptions(), &target);
  const DetectionTotals totals = Summarize(results);
  std::size_t tags = 0, decoded = 0, dropped = 0, duplicates = 0;
  for (const DetectionResult& r : results) {
    tags += r.observation.tags.size();
    decoded += static_cast<std::size_t>(r.num_decoded);
    dropped += static_cast<std::size_t>(r.num_not_on_target);
    duplicates += static_cast<std::size_t>(r.num_duplicates_dropped);
  }
  EXPECT_EQ(totals.num_images, jobs_.size());
  EXPECT_EQ(totals.num_tags, tags);
  EXPECT_EQ(totals.num_decoded, decoded);
  EXPECT_EQ(totals.num_not_on_target, dropped);
  EXPECT_EQ(totals.num_duplicates_dropped, duplicates);
  EXPECT_GE(totals.num_duplicate_ids, 1u);
  // Every decoded tag is either kept or dropped for one stated reason.
  EXPECT_EQ(totals.num_decoded, totals.num_tags + totals.num_not_on_target +
                                    totals.num_duplicates_dropped + totals.num_low_margin);
}

TEST_F(BatchDetectionTest, ProgressRisesToTotalOnTheCallingThread) {
  const auto caller = std::this_thread::get_id();
  std::vector<std::size_t> seen;
  DetectImageFiles(jobs_, DetectorOptions(), nullptr, 2, [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(total, jobs_.size());
    seen.push_back(done);
  });
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), 0u);
  EXPECT_EQ(seen.back(), jobs_.size());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
}

TEST_F(BatchDetectionTest, TimeOrderedObservationsSortByTimeThenCamera) {
  jobs_.push_back(ImageJob{0, jobs_[3].t_ns, jobs_[0].file});  // same time as job 3 (cam 1)
  const auto observations = TimeOrderedObservations(DetectImageFiles(jobs_, {}, nullptr));
  ASSERT_EQ(observations.size(), jobs_.size());
  for (std::size_t i = 1; i < observations.size(); ++i) {
    const auto& a = observations[i - 1];
    const auto& b = observations[i];
    EXPECT_TRUE(a.t_ns < b.t_ns || (a.t_ns == b.t_ns && a.cam < b.cam)) << i;
  }
}

TEST_F(BatchDetectionTest, AnUnreadableImageStopsTheRunAndIsNamed) {
  jobs_[7].file = dir_ / "does_not_exist.png";
  try {
    DetectImageFiles(jobs_, DetectorOptions(), nullptr, 2);
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.png"), std::string::npos) << e.what();
  }
}

TEST_F(BatchDetectionTest, AThrowingProgressCallbackStopsTheRun) {
  EXPECT_THROW(DetectImageFiles(jobs_, DetectorOptions(), nullptr, 2,
                                [](std::size_t done, std::size_t) {
                                  if (done > 0) throw std::runtime_error("user cancelled");
                                }),
               std::runtime_error);
}

TEST(BatchDetection, RejectsBadArgumentsAndHandlesNoJobs) {
  EXPECT_THROW(DetectImageFiles({}, DetectorOptions(), nullptr, 0), std::invalid_argument);
  DetectorOptions bad;
  bad.nthreads = 0;
  EXPECT_THROW(DetectImageFiles({}, bad, nullptr, 2), std::invalid_argument);
  DetectorOptions other_family;
  other_family.family = "tag16h5";
  const TargetModel target = MakeTarget({1});
  EXPECT_THROW(DetectImageFiles({}, other_family, &target, 2), std::invalid_argument);

  std::vector<std::size_t> seen;
  EXPECT_TRUE(
      DetectImageFiles({}, DetectorOptions(), nullptr, 2, [&](std::size_t done, std::size_t) {
        seen.push_back(done);
      }).empty());
  EXPECT_EQ(seen, std::vector<std::size_t>{0});
}

}  // namespace
}  // namespace camnet
