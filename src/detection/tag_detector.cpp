#include "camnet/detection/tag_detector.h"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/common/zarray.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "detection/edge_refinement.h"
#include "detection/tag_family_table.h"

namespace camnet {
namespace {

// THE conversion from libapriltag's pixel convention (pixel centres at +0.5)
// to OpenCV's (pixel centres on integers). Nothing else in camnet shifts
// detector coordinates.
constexpr double kAprilTagToOpenCvShift = -0.5;

Eigen::Vector2d FromAprilTagPixel(const double xy[2]) {
  return {xy[0] + kAprilTagToOpenCvShift, xy[1] + kAprilTagToOpenCvShift};
}

TagDetection ToTagDetection(const apriltag_detection_t& det) {
  TagDetection tag;
  tag.tag_id = det.id;
  for (int k = 0; k < 4; ++k) tag.corners[k] = FromAprilTagPixel(det.p[k]);
  tag.center = FromAprilTagPixel(det.c);
  tag.hamming = det.hamming;
  tag.decision_margin = det.decision_margin;
  return tag;
}

// libapriltag 3.3 crashes (segfault, or a division by zero at
// quad_decimate 1.5) when the decimated image is under about 3 pixels either
// way; measured safe from 4 * quad_decimate up. And no tag fits in an image
// narrower than the tag's printed width at one pixel per module. Below the
// larger of the two, an image cannot hold a tag and is skipped.
int MinImageSide(const apriltag_family_t& family, double quad_decimate) {
  return std::max(static_cast<int>(family.total_width),
                  static_cast<int>(std::ceil(4.0 * quad_decimate)));
}

// Where the diagonals of the quad cross: the homography centre of the square.
Eigen::Vector2d DiagonalsCrossing(const std::array<Eigen::Vector2d, 4>& c) {
  Eigen::Matrix2d A;
  A << c[2] - c[0], c[1] - c[3];
  const Eigen::Vector2d st = A.partialPivLu().solve(c[1] - c[0]);
  return c[0] + st(0) * (c[2] - c[0]);
}

}  // namespace

DetectionResult SelectTargetTags(const std::vector<TagDetection>& decoded, int cam,
                                 std::int64_t t_ns, const TargetModel* target,
                                 double min_decision_margin) {
  DetectionResult result;
  result.observation.cam = cam;
  result.observation.t_ns = t_ns;
  result.num_decoded = static_cast<int>(decoded.size());

  std::vector<const TagDetection*> candidates;
  for (const TagDetection& tag : decoded) {
    if (tag.decision_margin < min_decision_margin) {
      ++result.num_low_margin;
    } else if (target != nullptr && target->FindTag(tag.tag_id) == nullptr) {
      ++result.num_not_on_target;
    } else {
      candidates.push_back(&tag);
    }
  }

  // std::map keeps the ids sorted, which orders both the kept tags and the
  // reported duplicates.
  std::map<int, std::vector<const TagDetection*>> by_id;
  for (const TagDetection* tag : candidates) by_id[tag->tag_id].push_back(tag);
  for (const auto& [id, copies] : by_id) {
    if (copies.size() == 1) {
      result.observation.tags.push_back(TagObservation{id, copies.front()->corners});
    } else {
      result.duplicate_ids.push_back(id);
      result.num_duplicates_dropped += static_cast<int>(copies.size());
    }
  }
  return result;
}

struct TagDetector::Impl {
  DetectorOptions options;
  const detection_internal::TagFamilyFunctions* family_functions = nullptr;
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  // Images smaller than this either way are not handed to libapriltag (see
  // MinImageSide).
  int min_image_side = 0;
  // Modules across the black square, when subpixel_edges applies to the family (a
  // one-module black border inside a one-module white quiet zone); 0 otherwise.
  int refine_border_modules = 0;
  // A private copy of the input for the case where libapriltag writes to it.
  std::vector<std::uint8_t> scratch;

  ~Impl() {
    if (detector != nullptr) apriltag_detector_destroy(detector);
    if (family != nullptr) family_functions->destroy(family);
  }
};

TagDetector::TagDetector(const DetectorOptions& options) : impl_(std::make_unique<Impl>()) {
  options.Validate();
  impl_->options = options;
  impl_->family_functions = detection_internal::FindTagFamilyFunctions(options.family);
  impl_->family = impl_->family_functions->create();
  impl_->detector = apriltag_detector_create();
  if (impl_->family == nullptr || impl_->detector == nullptr) {
    throw std::runtime_error("TagDetector: libapriltag could not create the detector");
  }
  apriltag_detector_t& td = *impl_->detector;
  td.nthreads = options.nthreads;
  td.quad_decimate = static_cast<float>(options.quad_decimate);
  td.quad_sigma = static_cast<float>(options.quad_sigma);
  td.refine_edges = options.refine_edges;
  td.decode_sharpening = options.decode_sharpening;
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, options.max_hamming);
  impl_->min_image_side = MinImageSide(*impl_->family, options.quad_decimate);
  const apriltag_family_t& family = *impl_->family;
  if (options.subpixel_edges && !family.reversed_border &&
      family.total_width == family.width_at_border + 2) {
    impl_->refine_border_modules = family.width_at_border;
  }
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

const DetectorOptions& TagDetector::options() const { return impl_->options; }

std::vector<TagDetection> TagDetector::DetectAll(const GrayImageView& image) {
  CheckGrayImageView(image);
  std::vector<TagDetection> tags;
  if (std::min(image.width, image.height) < impl_->min_image_side) return tags;

  // At quad_decimate 1 with quad_sigma > 0, libapriltag 3.3 blurs its input
  // in place (and then decodes from the blurred pixels): give it a copy so
  // the caller's image stays untouched. Otherwise it only reads the input.
  const bool writes_input = impl_->options.quad_decimate <= 1.0 && impl_->options.quad_sigma > 0.0;
  if (writes_input) {
    impl_->scratch.resize(static_cast<std::size_t>(image.width) * image.height);
    for (int row = 0; row < image.height; ++row) {
      std::memcpy(impl_->scratch.data() + static_cast<std::size_t>(row) * image.width,
                  image.data + static_cast<std::size_t>(row) * image.stride,
                  static_cast<std::size_t>(image.width));
    }
  }
  image_u8_t im = writes_input
                      ? image_u8_t{image.width, image.height, image.width, impl_->scratch.data()}
                      : image_u8_t{image.width, image.height, image.stride,
                                   const_cast<std::uint8_t*>(image.data)};
  zarray_t* detections = apriltag_detector_detect(impl_->detector, &im);
  // libapriltag 3.3 returns an empty list, not an error, when it cannot start its nthreads
  // worker threads (its pool is then left null): report that instead of "no tags".
  if (impl_->options.nthreads > 1 && impl_->detector->wp == nullptr) {
    if (detections != nullptr) apriltag_detections_destroy(detections);
    throw std::runtime_error("TagDetector: libapriltag could not start its " +
                             std::to_string(impl_->options.nthreads) +
                             " worker threads (detector nthreads); lower nthreads");
  }
  if (detections == nullptr) return tags;
  tags.reserve(static_cast<std::size_t>(zarray_size(detections)));
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    TagDetection tag = ToTagDetection(*det);
    if (impl_->refine_border_modules > 0) {
      if (const auto corners = detection_internal::RefineTagEdges(image, tag.corners,
                                                                  impl_->refine_border_modules)) {
        tag.corners = *corners;
        tag.center = DiagonalsCrossing(tag.corners);
      }
    }
    // A quad's corners come from fitted lines and can land a fraction of a pixel past the
    // border for a tag cut by it; a corner outside the image was not seen, and datasets refuse
    // one (ReadDetectionsCsv), so such a tag is not reported.
    const bool inside = std::all_of(tag.corners.begin(), tag.corners.end(), [&](const auto& c) {
      return c.x() >= -0.5 && c.x() <= image.width - 0.5 && c.y() >= -0.5 &&
             c.y() <= image.height - 0.5;
    });
    if (inside) tags.push_back(tag);
  }
  apriltag_detections_destroy(detections);

  std::sort(tags.begin(), tags.end(), [](const TagDetection& a, const TagDetection& b) {
    return std::make_tuple(a.tag_id, a.corners[0].x(), a.corners[0].y()) <
           std::make_tuple(b.tag_id, b.corners[0].x(), b.corners[0].y());
  });
  return tags;
}

DetectionResult TagDetector::Detect(const GrayImageView& image, int cam, std::int64_t t_ns,
                                    const TargetModel* target) {
  if (target != nullptr && target->family() != impl_->options.family) {
    throw std::invalid_argument("TagDetector::Detect: the target's tags are " + target->family() +
                                " but the detector decodes " + impl_->options.family);
  }
  return SelectTargetTags(DetectAll(image), cam, t_ns, target, impl_->options.min_decision_margin);
}

}  // namespace camnet
