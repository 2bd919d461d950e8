#pragma once
// The target as one camera sees it: which panels show their printed face,
// which show the back of their plate, and the order to paint them in.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "camnet/sim/render_options.h"
#include "camnet/target/target_model.h"

namespace camnet::internal {

// One panel in the camera: its printed face (front) or, when it faces away, the back of the
// plate carrying it.
struct PanelView {
  int panel = -1;
  bool front = true;
  // Brightness factor from the viewing angle (RenderOptions::panel_shading).
  double shade = 1.0;
  // Panel (x, y, 1) -> undistorted pixel, homogeneous: K [r1 r2 t] of T_cam_panel.
  Eigen::Matrix3d H_pixel_panel = Eigen::Matrix3d::Identity();
  // Outer outline in the panel frame (min x, min y, max x, max y): the plate when plates are
  // drawn, else the panel; and its corners in the camera frame and in undistorted pixels.
  Eigen::Vector4d outline_panel = Eigen::Vector4d::Zero();
  std::array<Eigen::Vector3d, 4> outline_cam;
  std::array<Eigen::Vector2d, 4> outline_pixel;
  // Unit plane normal pointing to the camera's side, and the distance to the outline centre.
  Eigen::Vector3d normal_to_camera = Eigen::Vector3d::UnitZ();
  double distance = 0.0;
};

// Every panel that is drawn: printed faces toward the camera, and (with draw_plate_edges)
// plate backs. Quads with a corner closer than near_clip_m to the camera plane, or edge-on,
// are left out.
std::vector<PanelView> ViewPanels(const TargetModel& target, const Eigen::Matrix3d& K,
                                  const Eigen::Isometry3d& T_cam_robot,
                                  const RenderOptions& options);

// Indices into `views`, back to front. Two quads whose images overlap are ordered by their
// planes (the one entirely behind the other's plane first; for coplanar quads the plate back
// first); everything else, farthest first.
std::vector<int> BackToFront(const std::vector<PanelView>& views);

}  // namespace camnet::internal
