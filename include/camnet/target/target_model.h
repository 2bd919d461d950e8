#pragma once
// The rigid fiducial target the robot carries: planar panels fixed to the robot,
// each holding square AprilTags. Every corner's position in the robot frame
// follows from the panel poses and the tag layout, which come from the target
// config (see target_config.h), never from code.
//
// Frames. robot: x forward, y left, z up, origin on the floor under the robot
// centre. panel<k>: origin at the panel's centre, x right and y up as seen by a
// viewer facing the printed face, z out of the face toward that viewer.
// A tag of side s (the black square, AprilTag's `tag_size`) centred at (cx, cy)
// has its corners, in AprilTag's detection order, at
//   p0 = (cx - s/2, cy - s/2)  bottom-left     p1 = (cx + s/2, cy - s/2)  bottom-right
//   p2 = (cx + s/2, cy + s/2)  top-right       p3 = (cx - s/2, cy + s/2)  top-left
// with z = 0 in the panel frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace camnet {

struct TargetTag {
  int id = -1;
  int panel = -1;                                          // index into TargetModel::panels()
  Eigen::Vector2d center_panel = Eigen::Vector2d::Zero();  // metres, panel frame
  double size = 0.0;  // side of the black square (AprilTag tag_size), metres
  std::array<Eigen::Vector3d, 4> corners_panel;  // detection order p0..p3, z = 0
};

struct TargetPanel {
  int index = -1;  // position in TargetModel::panels()
  std::string name;
  Eigen::Isometry3d T_robot_panel = Eigen::Isometry3d::Identity();
  double width = 0.0;        // along panel x, metres
  double height = 0.0;       // along panel y, metres
  std::vector<int> tag_ids;  // the tags printed on this panel
};

// A tag with its corners filled in from its centre and size (detection order).
TargetTag MakeTargetTag(int id, int panel, const Eigen::Vector2d& center_panel, double size);

// Tag families the target may use (only tag36h11 for now).
bool IsSupportedTagFamily(const std::string& family);

class TargetModel {
 public:
  // Validates the whole target and throws std::invalid_argument naming the
  // offending panel or tag: unsupported family; no tags; panel indices not
  // 0..n-1; duplicate or empty panel names; non-positive sizes; a pose that is
  // not a rigid transform; duplicate tag ids or ids outside the family; a tag
  // whose corners disagree with its centre and size (use MakeTargetTag); a tag
  // (with its white quiet border) outside its panel or overlapping another tag;
  // panel tag_ids disagreeing with the tags; two panels that intersect beyond
  // touching along a common edge.
  TargetModel(std::string family, std::vector<TargetPanel> panels, std::vector<TargetTag> tags);

  const std::string& family() const { return family_; }
  const std::vector<TargetPanel>& panels() const { return panels_; }
  const std::vector<TargetTag>& tags() const { return tags_; }

  // nullptr if the id is not on the target.
  const TargetTag* FindTag(int id) const;
  // The tag's four corners (detection order) in the robot frame; throws
  // std::out_of_range if the id is not on the target.
  std::array<Eigen::Vector3d, 4> CornersInRobot(int id) const;

  std::size_t NumTags() const { return tags_.size(); }
  std::size_t NumCorners() const { return 4 * tags_.size(); }

  // Axis-aligned bounding box (min, max) of all tag corners in the robot frame.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> ExtentInRobot() const;

 private:
  std::string family_;
  std::vector<TargetPanel> panels_;
  std::vector<TargetTag> tags_;
  std::unordered_map<int, std::size_t> index_of_id_;
};

}  // namespace camnet
