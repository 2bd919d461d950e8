#pragma once
// Detection over many image files with several worker threads. Each worker
// owns its TagDetector (a detector is not thread-safe) and decodes its own
// files, so decoding PNGs runs in parallel too. Results come back in job
// order whatever the scheduling, so the output does not depend on the number
// of workers.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "camnet/core/image_observation.h"
#include "camnet/detection/detector_options.h"
#include "camnet/detection/tag_detector.h"
#include "camnet/target/target_model.h"

namespace camnet {

struct ImageJob {
  int cam = 0;
  std::int64_t t_ns = 0;
  std::filesystem::path file;
};

// Sums over all images of the per-image counts in DetectionResult.
struct DetectionTotals {
  std::size_t num_images = 0;
  std::size_t num_images_with_tags = 0;  // images with at least one kept tag
  std::size_t num_tags = 0;              // kept tags
  std::size_t num_decoded = 0;
  std::size_t num_low_margin = 0;
  std::size_t num_not_on_target = 0;
  std::size_t num_duplicate_ids = 0;  // (image, id) pairs with more than one copy
  std::size_t num_duplicates_dropped = 0;
};

DetectionTotals Summarize(const std::vector<DetectionResult>& results);

// Called on the calling thread (never concurrently): once with done = 0, then
// as images finish:
// done = images finished so far, total = number of jobs. Ends with done == total.
using DetectionProgress = std::function<void(std::size_t done, std::size_t total)>;

// Detects every job's image with `num_workers` threads (each capped to the
// number of jobs) and returns one DetectionResult per job, in job order.
// Throws std::invalid_argument for bad options or num_workers < 1, and
// rethrows the first error a worker met (e.g. std::runtime_error naming an
// unreadable file) after stopping the others.
std::vector<DetectionResult> DetectImageFiles(const std::vector<ImageJob>& jobs,
                                              const DetectorOptions& options,
                                              const TargetModel* target, int num_workers = 2,
                                              const DetectionProgress& progress = {});

// The observations of `results`, ordered by time, then camera (the order
// detections.csv keeps).
std::vector<ImageObservation> TimeOrderedObservations(const std::vector<DetectionResult>& results);

}  // namespace camnet
