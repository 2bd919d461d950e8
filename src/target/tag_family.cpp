#include "target/tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

namespace camnet::internal {
namespace {

TagFamilyInfo ReadFamily(apriltag_family_t* (*create)(), void (*destroy)(apriltag_family_t*)) {
  apriltag_family_t* family = create();
  TagFamilyInfo info{family->name, static_cast<int>(family->ncodes), family->width_at_border,
                     family->total_width};
  destroy(family);
  return info;
}

}  // namespace

std::optional<TagFamilyInfo> FindTagFamily(const std::string& name) {
  // Only families whose black border is the outermost dark ring: the renderer
  // and the quiet-border checks assume it (tag36h11's reversed_border is false).
  static const TagFamilyInfo kTag36h11 = ReadFamily(&tag36h11_create, &tag36h11_destroy);
  if (name == kTag36h11.name) return kTag36h11;
  return std::nullopt;
}

std::string SupportedTagFamilies() { return "tag36h11"; }

}  // namespace camnet::internal
