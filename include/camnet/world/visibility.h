#pragma once
// When a camera sees a tag of the robot's target (the fast observation path
// and the simulator's scheduling both ask this). A tag is visible when, in
// this order of checks:
//   1. all four corners are in front of the camera,
//   2. its panel faces the camera,
//   3. the viewing angle (panel normal vs. the ray to the camera) is within
//      max_view_angle_deg,
//   4. all four projected corners are inside the image, image_margin_px in
//      from every border,
//   5. its apparent side, sqrt(projected area), is at least min_tag_side_px
//      (a far tag fails here: there is no separate range limit),
//   6. no other panel of the target lies between a corner and the camera,
//   7. no wall (Occluder) blocks a corner's line of sight.
// Side is the square root of the area because a tag seen from above is
// foreshortened along one axis only; the area is what the decoder has to work
// with.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

#include "camnet/world/occluder.h"
#include "camnet/world/world_camera.h"
#include "camnet/target/target_model.h"

namespace camnet {

struct VisibilityOptions {
  double max_view_angle_deg = 70.0;  // deg, in (0, 90)
  double image_margin_px = 5.0;      // px, >= 0: corners this far inside the border
  double min_tag_side_px = 15.0;     // px, >= 0: sqrt of the projected tag area

  // Throws std::invalid_argument naming the field out of range.
  void Validate() const;
};

enum class TagVisibility {
  kVisible,
  kBehindCamera,
  kBackFacing,
  kTooOblique,
  kOutsideImage,
  kTooSmall,
  kOccludedByTarget,
  kOccludedByWall,
};

// "visible", "behind_camera", ...
const char* TagVisibilityName(TagVisibility v);

struct ProjectedTag {
  int tag_id = -1;
  int panel = -1;
  TagVisibility visibility = TagVisibility::kBehindCamera;
  // Noise-free pixel corners (p0..p3); meaningful from check 4 on (kVisible,
  // kTooSmall, kOccluded*).
  std::array<Eigen::Vector2d, 4> corners = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                            Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double side_px = 0.0;         // sqrt(projected area), px
  double view_angle_rad = 0.0;  // panel normal vs. ray to the camera
  double range_m = 0.0;         // tag centre to the camera centre
};

class VisibilityModel {
 public:
  // Validates `options`; `occluder` may be null (no walls).
  VisibilityModel(const TargetModel& target, VisibilityOptions options,
                  std::shared_ptr<const Occluder> occluder = nullptr);

  // Every tag of the target with its verdict, in target order.
  std::vector<ProjectedTag> ProjectAll(const WorldCamera& camera,
                                       const Eigen::Isometry3d& T_world_robot) const;
  // Only the visible tags, sorted by id.
  std::vector<ProjectedTag> Visible(const WorldCamera& camera,
                                    const Eigen::Isometry3d& T_world_robot) const;

  const TargetModel& target() const { return target_; }
  const VisibilityOptions& options() const { return options_; }

 private:
  struct PanelGeometry {
    Eigen::Vector3d center, axis_x, axis_y, normal;  // robot frame
    double half_width, half_height;
  };
  ProjectedTag Check(std::size_t tag_index, const WorldCamera& camera,
                     const Eigen::Isometry3d& T_cam_robot, const Eigen::Isometry3d& T_world_robot,
                     const Eigen::Vector3d& cam_in_robot) const;
  bool HiddenByOtherPanel(const Eigen::Vector3d& p_robot, const Eigen::Vector3d& cam_in_robot,
                          int own_panel) const;

  TargetModel target_;
  VisibilityOptions options_;
  std::shared_ptr<const Occluder> occluder_;
  std::vector<PanelGeometry> panels_;
  std::vector<std::array<Eigen::Vector3d, 4>> corners_robot_;  // per tag, target order
  std::vector<Eigen::Vector3d> centers_robot_;
};

// Projects p_cam and tells whether it lands inside the image shrunk by
// margin_px. Points whose undistorted (pinhole) projection is far outside the
// image are rejected before distortion: the distortion polynomial folds such
// points back into the image, which a real lens does not.
bool ProjectIntoImage(const CameraModel& camera, const Eigen::Vector3d& p_cam, double margin_px,
                      Eigen::Vector2d* uv);

// How many panels have at least `min_tags` tags in `visible`.
int CountPanelsSeen(const std::vector<ProjectedTag>& visible, int min_tags);

}  // namespace camnet
