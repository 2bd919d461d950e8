#include "camnet/target/target_model.h"

#include <algorithm>
#include <limits>
#include <set>
#include <stdexcept>

#include "target/panel_geometry.h"
#include "target/tag_family.h"

namespace camnet {
namespace {

[[noreturn]] void Invalid(const std::string& what) {
  throw std::invalid_argument("TargetModel: " + what);
}

std::string TagLabel(const TargetTag& tag) { return "tag " + std::to_string(tag.id); }

}  // namespace

TargetTag MakeTargetTag(int id, int panel, const Eigen::Vector2d& center_panel, double size) {
  TargetTag tag;
  tag.id = id;
  tag.panel = panel;
  tag.center_panel = center_panel;
  tag.size = size;
  const double h = size / 2;
  const double cx = center_panel.x();
  const double cy = center_panel.y();
  tag.corners_panel = {Eigen::Vector3d(cx - h, cy - h, 0.0), Eigen::Vector3d(cx + h, cy - h, 0.0),
                       Eigen::Vector3d(cx + h, cy + h, 0.0), Eigen::Vector3d(cx - h, cy + h, 0.0)};
  return tag;
}

bool IsSupportedTagFamily(const std::string& family) {
  return internal::FindTagFamily(family).has_value();
}

TargetModel::TargetModel(std::string family, std::vector<TargetPanel> panels,
                         std::vector<TargetTag> tags)
    : family_(std::move(family)), panels_(std::move(panels)), tags_(std::move(tags)) {
  const auto info = internal::FindTagFamily(family_);
  if (!info) {
    Invalid("unsupported tag family '" + family_ +
            "' (supported: " + internal::SupportedTagFamilies() + ")");
  }
  if (panels_.empty()) Invalid("a target needs at least one panel");
  if (tags_.empty()) Invalid("a target needs at least one tag");

  std::set<std::string> names;
  for (std::size_t k = 0; k < panels_.size(); ++k) {
    const TargetPanel& panel = panels_[k];
    const std::string label = "panel " + std::to_string(k) + " '" + panel.name + "'";
    if (panel.index != static_cast<int>(k)) {
      Invalid(label + " has index " + std::to_string(panel.index) + ", expected its position " +
              std::to_string(k));
    }
    if (panel.name.empty()) Invalid("panel " + std::to_string(k) + " has an empty name");
    if (!names.insert(panel.name).second) Invalid(label + ": duplicate panel name");
    if (!(panel.width > 0) || !(panel.height > 0)) {
      Invalid(label + ": width and height must be positive");
    }
    if (const auto reason = internal::NonRigidReason(panel.T_robot_panel)) {
      Invalid(label + ": " + *reason);
    }
  }

  const double bordered_scale = internal::BorderedTagSize(*info, 1.0);
  std::vector<std::vector<int>> ids_on_panel(panels_.size());
  for (std::size_t i = 0; i < tags_.size(); ++i) {
    const TargetTag& tag = tags_[i];
    if (tag.id < 0 || tag.id >= info->num_codes) {
      Invalid(TagLabel(tag) + ": id outside " + family_ + " (0.." +
              std::to_string(info->num_codes - 1) + ")");
    }
    if (!index_of_id_.emplace(tag.id, i).second) Invalid(TagLabel(tag) + ": duplicate tag id");
    if (tag.panel < 0 || tag.panel >= static_cast<int>(panels_.size())) {
      Invalid(TagLabel(tag) + ": panel index " + std::to_string(tag.panel) + " out of range");
    }
    if (!(tag.size > 0)) Invalid(TagLabel(tag) + ": size must be positive");
    const TargetTag expected = MakeTargetTag(tag.id, tag.panel, tag.center_panel, tag.size);
    for (int c = 0; c < 4; ++c) {
      if (!((tag.corners_panel[c] - expected.corners_panel[c]).norm() <= 1e-9)) {
        Invalid(TagLabel(tag) +
                ": corners disagree with its centre and size (build tags with MakeTargetTag)");
      }
    }
    const TargetPanel& panel = panels_[tag.panel];
    if (!internal::SquareInsideRectangle(tag.center_panel, tag.size * bordered_scale, panel.width,
                                         panel.height)) {
      Invalid(TagLabel(tag) + " (with its white border) extends outside panel '" + panel.name +
              "'");
    }
    for (int other_id : ids_on_panel[tag.panel]) {
      const TargetTag& other = tags_[index_of_id_.at(other_id)];
      if (internal::SquaresOverlap(tag.center_panel, tag.size * bordered_scale, other.center_panel,
                                   other.size * bordered_scale)) {
        Invalid(TagLabel(tag) + " (with its white border) overlaps tag " +
                std::to_string(other.id) + " on panel '" + panel.name + "'");
      }
    }
    ids_on_panel[tag.panel].push_back(tag.id);
  }

  for (std::size_t k = 0; k < panels_.size(); ++k) {
    std::vector<int> listed = panels_[k].tag_ids;
    std::vector<int> actual = ids_on_panel[k];
    std::sort(listed.begin(), listed.end());
    std::sort(actual.begin(), actual.end());
    if (listed != actual) {
      Invalid("panel '" + panels_[k].name + "': tag_ids do not match the tags placed on it");
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (const auto why = internal::PanelIntersection(panels_[j], panels_[k])) {
        Invalid("panels '" + panels_[j].name + "' and '" + panels_[k].name + "' are " + *why);
      }
    }
  }
}

const TargetTag* TargetModel::FindTag(int id) const {
  const auto it = index_of_id_.find(id);
  return it == index_of_id_.end() ? nullptr : &tags_[it->second];
}

std::array<Eigen::Vector3d, 4> TargetModel::CornersInRobot(int id) const {
  const TargetTag* tag = FindTag(id);
  if (tag == nullptr) {
    throw std::out_of_range("TargetModel::CornersInRobot: tag " + std::to_string(id) +
                            " is not on the target");
  }
  const Eigen::Isometry3d& T_robot_panel = panels_[tag->panel].T_robot_panel;
  std::array<Eigen::Vector3d, 4> corners_robot;
  for (int c = 0; c < 4; ++c) corners_robot[c] = T_robot_panel * tag->corners_panel[c];
  return corners_robot;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> TargetModel::ExtentInRobot() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const TargetTag& tag : tags_) {
    for (const Eigen::Vector3d& p_robot : CornersInRobot(tag.id)) {
      lo = lo.cwiseMin(p_robot);
      hi = hi.cwiseMax(p_robot);
    }
  }
  return {lo, hi};
}

}  // namespace camnet
