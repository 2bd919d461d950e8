#include "camnet/world/visibility.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace camnet {
namespace {

// Pinhole coordinates further outside the image than this fraction of its
// size are rejected before distortion: the polynomial can fold far-off points
// back into the image.
constexpr double kUndistortedSlack = 0.3;

double QuadArea(const std::array<Eigen::Vector2d, 4>& q) {
  double twice = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = q[i];
    const Eigen::Vector2d& b = q[(i + 1) % 4];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return std::abs(twice) / 2.0;
}

}  // namespace

bool ProjectIntoImage(const CameraModel& camera, const Eigen::Vector3d& p_cam, double margin_px,
                      Eigen::Vector2d* uv) {
  if (!(p_cam.z() > 0.0)) return false;
  const double u = camera.fx() * p_cam.x() / p_cam.z() + camera.cx();
  const double v = camera.fy() * p_cam.y() / p_cam.z() + camera.cy();
  const double slack_u = kUndistortedSlack * camera.width;
  const double slack_v = kUndistortedSlack * camera.height;
  if (u < -slack_u || u > camera.width + slack_u || v < -slack_v || v > camera.height + slack_v) {
    return false;
  }
  return camera.Project(p_cam, uv) && camera.InImage(*uv, margin_px);
}

void VisibilityOptions::Validate() const {
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg < 90.0)) {
    throw std::invalid_argument("VisibilityOptions: max_view_angle_deg must be in (0, 90), got " +
                                std::to_string(max_view_angle_deg));
  }
  if (!(image_margin_px >= 0.0) || !std::isfinite(image_margin_px)) {
    throw std::invalid_argument("VisibilityOptions: image_margin_px must be >= 0");
  }
  if (!(min_tag_side_px >= 0.0) || !std::isfinite(min_tag_side_px)) {
    throw std::invalid_argument("VisibilityOptions: min_tag_side_px must be >= 0");
  }
}

const char* TagVisibilityName(TagVisibility v) {
  switch (v) {
    case TagVisibility::kVisible:
      return "visible";
    case TagVisibility::kBehindCamera:
      return "behind_camera";
    case TagVisibility::kBackFacing:
      return "back_facing";
    case TagVisibility::kTooOblique:
      return "too_oblique";
    case TagVisibility::kOutsideImage:
      return "outside_image";
    case TagVisibility::kTooSmall:
      return "too_small";
    case TagVisibility::kOccludedByTarget:
      return "occluded_by_target";
    case TagVisibility::kOccludedByWall:
      return "occluded_by_wall";
  }
  return "unknown";
}

VisibilityModel::VisibilityModel(const TargetModel& target, VisibilityOptions options,
                                 std::shared_ptr<const Occluder> occluder)
    : target_(target), options_(options), occluder_(std::move(occluder)) {
  options_.Validate();
  for (const TargetPanel& panel : target_.panels()) {
    const Eigen::Matrix3d R = panel.T_robot_panel.linear();
    panels_.push_back(PanelGeometry{panel.T_robot_panel.translation(), R.col(0), R.col(1), R.col(2),
                                    panel.width / 2, panel.height / 2});
  }
  for (const TargetTag& tag : target_.tags()) {
    corners_robot_.push_back(target_.CornersInRobot(tag.id));
    const Eigen::Isometry3d& T = target_.panels()[tag.panel].T_robot_panel;
    centers_robot_.push_back(T * Eigen::Vector3d(tag.center_panel.x(), tag.center_panel.y(), 0));
  }
}

bool VisibilityModel::HiddenByOtherPanel(const Eigen::Vector3d& p_robot,
                                         const Eigen::Vector3d& cam_in_robot, int own_panel) const {
  for (std::size_t k = 0; k < panels_.size(); ++k) {
    if (static_cast<int>(k) == own_panel) continue;
    const PanelGeometry& g = panels_[k];
    const double da = g.normal.dot(p_robot - g.center);
    const double db = g.normal.dot(cam_in_robot - g.center);
    // The segment crosses the panel's plane strictly between its ends.
    if ((da > 0.0 && db > 0.0) || (da < 0.0 && db < 0.0) || da == db) continue;
    const double t = da / (da - db);
    if (t <= 1e-9 || t >= 1.0) continue;
    const Eigen::Vector3d hit = p_robot + t * (cam_in_robot - p_robot) - g.center;
    if (std::abs(hit.dot(g.axis_x)) <= g.half_width &&
        std::abs(hit.dot(g.axis_y)) <= g.half_height) {
      return true;
    }
  }
  return false;
}

ProjectedTag VisibilityModel::Check(std::size_t tag_index, const WorldCamera& camera,
                                    const Eigen::Isometry3d& T_cam_robot,
                                    const Eigen::Isometry3d& T_world_robot,
                                    const Eigen::Vector3d& cam_in_robot) const {
  const TargetTag& tag = target_.tags()[tag_index];
  ProjectedTag out;
  out.tag_id = tag.id;
  out.panel = tag.panel;

  std::array<Eigen::Vector3d, 4> p_cam;
  for (int k = 0; k < 4; ++k) {
    p_cam[k] = T_cam_robot * corners_robot_[tag_index][k];
    if (!(p_cam[k].z() > 0.0)) {
      out.visibility = TagVisibility::kBehindCamera;
      return out;
    }
  }
  const Eigen::Vector3d to_camera = cam_in_robot - centers_robot_[tag_index];
  out.range_m = to_camera.norm();
  const double cos_angle = panels_[tag.panel].normal.dot(to_camera) / out.range_m;
  out.view_angle_rad = std::acos(std::clamp(cos_angle, -1.0, 1.0));
  if (cos_angle <= 0.0) {
    out.visibility = TagVisibility::kBackFacing;
    return out;
  }
  if (out.view_angle_rad > options_.max_view_angle_deg * std::numbers::pi / 180.0) {
    out.visibility = TagVisibility::kTooOblique;
    return out;
  }

  for (int k = 0; k < 4; ++k) {
    if (!ProjectIntoImage(camera.camera, p_cam[k], options_.image_margin_px, &out.corners[k])) {
      out.visibility = TagVisibility::kOutsideImage;
      return out;
    }
  }
  out.side_px = std::sqrt(QuadArea(out.corners));
  if (out.side_px < options_.min_tag_side_px) {
    out.visibility = TagVisibility::kTooSmall;
    return out;
  }
  for (int k = 0; k < 4; ++k) {
    if (HiddenByOtherPanel(corners_robot_[tag_index][k], cam_in_robot, tag.panel)) {
      out.visibility = TagVisibility::kOccludedByTarget;
      return out;
    }
  }
  if (occluder_) {
    const Eigen::Vector3d cam_world = camera.T_world_cam.translation();
    for (int k = 0; k < 4; ++k) {
      if (occluder_->Blocks(T_world_robot * corners_robot_[tag_index][k], cam_world)) {
        out.visibility = TagVisibility::kOccludedByWall;
        return out;
      }
    }
  }
  out.visibility = TagVisibility::kVisible;
  return out;
}

std::vector<ProjectedTag> VisibilityModel::ProjectAll(
    const WorldCamera& camera, const Eigen::Isometry3d& T_world_robot) const {
  const Eigen::Isometry3d T_cam_robot = camera.T_world_cam.inverse(Eigen::Isometry) * T_world_robot;
  const Eigen::Vector3d cam_in_robot =
      T_world_robot.inverse(Eigen::Isometry) * camera.T_world_cam.translation();
  std::vector<ProjectedTag> out;
  out.reserve(target_.tags().size());
  for (std::size_t i = 0; i < target_.tags().size(); ++i) {
    out.push_back(Check(i, camera, T_cam_robot, T_world_robot, cam_in_robot));
  }
  return out;
}

std::vector<ProjectedTag> VisibilityModel::Visible(const WorldCamera& camera,
                                                   const Eigen::Isometry3d& T_world_robot) const {
  std::vector<ProjectedTag> all = ProjectAll(camera, T_world_robot);
  std::vector<ProjectedTag> visible;
  for (ProjectedTag& tag : all) {
    if (tag.visibility == TagVisibility::kVisible) visible.push_back(tag);
  }
  std::sort(visible.begin(), visible.end(),
            [](const ProjectedTag& a, const ProjectedTag& b) { return a.tag_id < b.tag_id; });
  return visible;
}

int CountPanelsSeen(const std::vector<ProjectedTag>& visible, int min_tags) {
  std::vector<int> per_panel;
  for (const ProjectedTag& tag : visible) {
    if (tag.panel >= static_cast<int>(per_panel.size())) per_panel.resize(tag.panel + 1, 0);
    ++per_panel[tag.panel];
  }
  return static_cast<int>(
      std::count_if(per_panel.begin(), per_panel.end(), [&](int n) { return n >= min_tags; }));
}

}  // namespace camnet
