#include "render_tag_textures.h"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>

#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace camnet::internal {
namespace {

struct FamilyDeleter {
  void operator()(apriltag_family_t* family) const { tag36h11_destroy(family); }
};
struct ImageDeleter {
  void operator()(image_u8_t* image) const { image_u8_destroy(image); }
};

}  // namespace

TagTextures::TagTextures(const TargetModel& target) {
  if (target.family() != "tag36h11") {
    throw std::invalid_argument("Renderer: cannot draw tag family '" + target.family() +
                                "' (supported: tag36h11)");
  }
  const std::unique_ptr<apriltag_family_t, FamilyDeleter> family(tag36h11_create());
  total_modules_ = family->total_width;
  border_modules_ = family->width_at_border;
  for (const TargetTag& tag : target.tags()) {
    if (tag.id < 0 || static_cast<std::uint32_t>(tag.id) >= family->ncodes) {
      throw std::invalid_argument("Renderer: tag id " + std::to_string(tag.id) +
                                  " is outside tag36h11");
    }
    const std::unique_ptr<image_u8_t, ImageDeleter> pattern(
        apriltag_to_image(family.get(), tag.id));
    if (pattern->width != total_modules_ || pattern->height != total_modules_) {
      throw std::runtime_error("Renderer: apriltag_to_image gave a " +
                               std::to_string(pattern->width) + "x" +
                               std::to_string(pattern->height) + " image, expected " +
                               std::to_string(total_modules_) + " modules across");
    }
    // Wrap with the library's stride (rows are padded), then copy so the texture owns its data.
    const cv::Mat base = cv::Mat(pattern->height, pattern->width, CV_8UC1, pattern->buf,
                                 static_cast<std::size_t>(pattern->stride))
                             .clone();
    std::vector<cv::Mat> levels(kNumLevels);
    for (int level = 0; level < kNumLevels; ++level) {
      const int side = total_modules_ << level;
      cv::resize(base, levels[level], cv::Size(side, side), 0, 0, cv::INTER_NEAREST);
    }
    levels_by_id_.emplace(tag.id, std::move(levels));
  }
}

int TagTextures::LevelFor(double samples_per_module) {
  if (!(samples_per_module >= 2.0)) return 0;
  const int level = static_cast<int>(std::floor(std::log2(samples_per_module)));
  return level < kNumLevels ? level : kNumLevels - 1;
}

const cv::Mat& TagTextures::Texture(int id, int level) const {
  const auto it = levels_by_id_.find(id);
  if (it == levels_by_id_.end()) {
    throw std::out_of_range("TagTextures: tag id " + std::to_string(id) + " is not on the target");
  }
  if (level < 0 || level >= kNumLevels) {
    throw std::out_of_range("TagTextures: level " + std::to_string(level) + " outside [0, " +
                            std::to_string(kNumLevels) + ")");
  }
  return it->second[level];
}

}  // namespace camnet::internal
