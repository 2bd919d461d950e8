#pragma once
// Every tag of the target as a pyramid of textures: libapriltag's own module
// pattern (apriltag_to_image, white quiet border included) upscaled
// nearest-neighbour to 1, 2, 4, ... texels per module. The renderer samples a
// texture bilinearly; picking the level whose texel spans 1-2 samples makes the
// bilinear ramp across each module edge exactly as wide as the sampling grid
// needs to place the edge at its true sub-pixel position (narrower ramps
// quantize the edge to the grid, wider ones only blur it).

#include <opencv2/core.hpp>
#include <unordered_map>
#include <vector>

#include "camnet/target/target_model.h"

namespace camnet::internal {

class TagTextures {
 public:
  // Levels 0..kNumLevels-1 hold 2^level texels per module.
  static constexpr int kNumLevels = 6;

  // Throws std::invalid_argument if libapriltag cannot draw the target's family.
  explicit TagTextures(const TargetModel& target);

  // Modules across the printed tag, quiet border included (tag36h11: 10), and across the
  // black border (8): a tag of black side s prints as a square of s * total / border.
  int total_modules() const { return total_modules_; }
  int border_modules() const { return border_modules_; }

  // The level whose texels are 1-2 samples wide for a module spanning `samples_per_module`
  // samples (clamped to the pyramid).
  static int LevelFor(double samples_per_module);

  // 8-bit texture of tag `id` at `level`: 0 = black module, 255 = white; row 0 is the tag's
  // top edge (panel +y), column 0 its left edge (panel -x). Throws std::out_of_range for an
  // id not on the target.
  const cv::Mat& Texture(int id, int level) const;

 private:
  int total_modules_ = 0;
  int border_modules_ = 0;
  std::unordered_map<int, std::vector<cv::Mat>> levels_by_id_;
};

}  // namespace camnet::internal
