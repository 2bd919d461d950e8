#pragma once
// What camnet needs to know about an AprilTag family, read from libapriltag
// itself so the numbers cannot drift from the detector's.

#include <optional>
#include <string>

namespace camnet::internal {

struct TagFamilyInfo {
  std::string name;
  int num_codes = 0;        // valid ids are 0 .. num_codes - 1
  int width_at_border = 0;  // modules across the black border (tag36h11: 8)
  int total_width = 0;      // modules across the printed tag incl. white border (10)
};

// nullopt for a family camnet does not support.
std::optional<TagFamilyInfo> FindTagFamily(const std::string& name);

// The supported family names, comma separated, for error messages.
std::string SupportedTagFamilies();

// Side of the printed tag including its white quiet border, for a black
// square of side `tag_size`.
inline double BorderedTagSize(const TagFamilyInfo& family, double tag_size) {
  return tag_size * family.total_width / family.width_at_border;
}

}  // namespace camnet::internal
