// Detection time per 640x480 image, and camnet's wrapper against a bare
// apriltag_detector_detect on the same image with the same settings. The image
// is the duckietown test image (5 real tags) when ../shared/data is present,
// else a synthetic one with 8 tags of 16-40 px on a textured background.
//
// Arg(0) = quad_decimate (1 or 2); everything else is libapriltag's default.

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
#include <benchmark/benchmark.h>

#include <time.h>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "camnet/detection/tag_detector.h"
#include "detection/synthetic_tags.h"
#include "test_support.h"

namespace camnet {
namespace {

const cv::Mat& BenchImage() {
  static const cv::Mat image = [] {
    const auto data = testing::SharedDataDir();
    const auto file = data / "real_apriltag/duckietown/test_image.png";
    if (!data.empty() && std::filesystem::exists(file)) {
      const GrayImage grey = LoadGrayImage(file);
      std::fprintf(stderr, "image: %s\n", file.c_str());
      return cv::Mat(grey.height, grey.width, CV_8UC1,
                     const_cast<std::uint8_t*>(grey.pixels.data()))
          .clone();
    }
    std::fprintf(stderr, "image: synthetic 640x480 (shared data not found)\n");
    std::vector<testing::PlacedTag> tags;
    for (int k = 0; k < 8; ++k) {
      tags.push_back({k, 30.0 + 150 * (k % 4), 60.0 + 200 * (k / 4), 2 + k % 3 * 1});
    }
    cv::Mat image = testing::RenderTags(640, 480, tags, 1, 0.8);
    // Texture so segmentation has clutter to sift through, like a real scene.
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 4.0);
    for (int r = 0; r < image.rows; ++r) {
      for (int c = 0; c < image.cols; ++c) {
        const double v = image.at<std::uint8_t>(r, c) + noise(rng);
        image.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(v);
      }
    }
    return image;
  }();
  return image;
}

void BM_CamnetDetect(benchmark::State& state) {
  const cv::Mat& image = BenchImage();
  DetectorOptions options;
  options.quad_decimate = static_cast<double>(state.range(0));
  TagDetector detector(options);
  const GrayImageView view = testing::ViewOfMat(image);
  std::size_t tags = 0;
  for (auto _ : state) {
    const DetectionResult result = detector.Detect(view, 0, 0, nullptr);
    tags = result.observation.tags.size();
    benchmark::DoNotOptimize(result);
  }
  state.counters["tags"] = static_cast<double>(tags);
}
BENCHMARK(BM_CamnetDetect)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_BareApriltagDetect(benchmark::State& state) {
  const cv::Mat& image = BenchImage();
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, family, 2);
  td->quad_decimate = static_cast<float>(state.range(0));
  image_u8_t im{image.cols, image.rows, static_cast<int32_t>(image.step[0]),
                const_cast<std::uint8_t*>(image.ptr<std::uint8_t>())};
  int tags = 0;
  for (auto _ : state) {
    zarray_t* detections = apriltag_detector_detect(td, &im);
    tags = zarray_size(detections);
    apriltag_detections_destroy(detections);
  }
  state.counters["tags"] = tags;
  apriltag_detector_destroy(td);
  tag36h11_destroy(family);
}
BENCHMARK(BM_BareApriltagDetect)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// camnet's wrapper against the bare library, alternating the two on every iteration so that
// a shared machine's load drifts through both alike: counters wrapper_ms, bare_ms (thread CPU
// per image), overhead = wrapper / bare - 1 (the acceptance item: <= 10 %), and the same for
// the wrapper with subpixel_edges off (overhead_no_refinement), which isolates what the edge
// re-measurement costs from the rest of the wrapper (the copy, the conversion, the sort).
double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

void BM_WrapperOverhead(benchmark::State& state) {
  const cv::Mat& image = BenchImage();
  DetectorOptions options;
  options.quad_decimate = static_cast<double>(state.range(0));
  TagDetector wrapper(options);
  options.subpixel_edges = false;
  TagDetector unrefined(options);
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, family, 2);
  td->quad_decimate = static_cast<float>(state.range(0));
  image_u8_t im{image.cols, image.rows, static_cast<int32_t>(image.step[0]),
                const_cast<std::uint8_t*>(image.ptr<std::uint8_t>())};
  const GrayImageView view = testing::ViewOfMat(image);
  double wrapper_ms = 0.0, unrefined_ms = 0.0, bare_ms = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadCpuMs();
    benchmark::DoNotOptimize(wrapper.Detect(view, 0, 0, nullptr));
    const double t1 = ThreadCpuMs();
    zarray_t* detections = apriltag_detector_detect(td, &im);
    apriltag_detections_destroy(detections);
    const double t2 = ThreadCpuMs();
    benchmark::DoNotOptimize(unrefined.Detect(view, 0, 0, nullptr));
    const double t3 = ThreadCpuMs();
    wrapper_ms += t1 - t0;
    bare_ms += t2 - t1;
    unrefined_ms += t3 - t2;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["wrapper_ms"] = wrapper_ms / n;
  state.counters["bare_ms"] = bare_ms / n;
  state.counters["overhead"] = wrapper_ms / bare_ms - 1.0;
  state.counters["overhead_no_refinement"] = unrefined_ms / bare_ms - 1.0;
  apriltag_detector_destroy(td);
  tag36h11_destroy(family);
}
BENCHMARK(BM_WrapperOverhead)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// What a new detector costs (tag36h11's decode table for 2 bit errors): why
// batch detection keeps one detector per worker for all its images.
void BM_DetectorConstruction(benchmark::State& state) {
  for (auto _ : state) {
    TagDetector detector;
    benchmark::DoNotOptimize(detector);
  }
}
BENCHMARK(BM_DetectorConstruction)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace camnet
