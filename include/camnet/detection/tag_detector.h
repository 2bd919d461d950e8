#pragma once
// AprilTag 3 detection of the target's tags in one grey image.
//
// Pixel convention: every coordinate camnet::TagDetector returns is in OpenCV
// pixels (pixel centres on integers, docs/conventions.md). libapriltag puts pixel
// centres at +0.5 (its (0, 0) is the top-left corner of the first pixel); the
// conversion happens in exactly one place, inside tag_detector.cpp.
// Corner order is libapriltag's p0..p3 (camnet/target/target_model.h).
//
// Thread safety: one TagDetector must not be used by two threads at once
// (libapriltag keeps per-detection state in the detector). Detect in parallel
// with one detector per thread (batch_detection.h does that).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "camnet/core/image_observation.h"
#include "camnet/detection/detector_options.h"
#include "camnet/detection/gray_image_view.h"
#include "camnet/target/target_model.h"

namespace camnet {

// One decoded tag, before any filtering.
struct TagDetection {
  int tag_id = -1;
  std::array<Eigen::Vector2d, 4> corners;            // OpenCV pixels, p0..p3
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // OpenCV pixels (homography centre)
  int hamming = 0;                                   // bit errors corrected
  double decision_margin = 0.0;  // grey levels; higher is a more confident decode
};

// What one image gave after filtering to the target.
struct DetectionResult {
  // The kept tags: on the target, decoded at least min_decision_margin, and
  // with an id seen once in the image; sorted by id.
  ImageObservation observation;
  int num_decoded = 0;        // tags libapriltag returned, before filtering
  int num_low_margin = 0;     // dropped: decision margin below min_decision_margin
  int num_not_on_target = 0;  // dropped: id not on the target
  // Target ids decoded more than once in this image (ascending). Which copy is
  // the real tag cannot be told, so every copy is dropped, never guessed.
  std::vector<int> duplicate_ids;
  int num_duplicates_dropped = 0;  // detections dropped for a duplicated id
};

// The filtering Detect applies, on its own: drops tags below
// `min_decision_margin`, then tags whose id is not on `target` (nullptr keeps
// every id), then every copy of an id that still occurs more than once.
DetectionResult SelectTargetTags(const std::vector<TagDetection>& decoded, int cam,
                                 std::int64_t t_ns, const TargetModel* target,
                                 double min_decision_margin);

class TagDetector {
 public:
  // Validates `options` (std::invalid_argument) and builds the libapriltag
  // detector. Building tag36h11's decode table for max_hamming 2 takes about
  // 0.1 s of CPU (bench_detection), so keep one detector for many images.
  explicit TagDetector(const DetectorOptions& options = {});
  ~TagDetector();
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // Every tag libapriltag decodes, in OpenCV pixels, sorted by id then by the
  // first corner. No filter is applied, min_decision_margin included, except
  // that a tag with a corner outside the image (u in [-0.5, width - 0.5], v in
  // [-0.5, height - 0.5]) is not reported: it was not seen whole. An image
  // too small to hold a tag gives none (libapriltag 3.3 would crash on it).
  // The caller's pixels are never modified. Throws std::invalid_argument for
  // an unusable view (CheckGrayImageView).
  std::vector<TagDetection> DetectAll(const GrayImageView& image);

  // DetectAll, then SelectTargetTags with this detector's min_decision_margin.
  // `target` may be nullptr (keep every id). Throws std::invalid_argument if the
  // target's tag family is not the detector's.
  DetectionResult Detect(const GrayImageView& image, int cam, std::int64_t t_ns,
                         const TargetModel* target);

  const DetectorOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace camnet
