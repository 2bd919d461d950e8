#include "render_scene.h"

#include <algorithm>
#include <cmath>

namespace camnet::internal {
namespace {

// Points this close to a plane (metres) count as on it: panels of one target touch along
// edges, and the faces of a plate may be modelled coplanar.
constexpr double kPlaneTolerance = 1e-6;
// Below this |cos| a quad is seen edge-on and covers no area worth a homography.
constexpr double kMinAbsCos = 1e-6;

// +1: every corner of b on a's camera side (or on the plane), -1: every corner behind it,
// 0: both sides, 2: all on the plane.
int SideOf(const PanelView& a, const PanelView& b) {
  const Eigen::Vector3d& n = a.normal_to_camera;
  const Eigen::Vector3d& p0 = a.outline_cam[0];
  bool any_front = false, any_back = false;
  for (const Eigen::Vector3d& p : b.outline_cam) {
    const double d = n.dot(p - p0);
    if (d > kPlaneTolerance) any_front = true;
    if (d < -kPlaneTolerance) any_back = true;
  }
  if (any_front && any_back) return 0;
  if (any_front) return 1;
  if (any_back) return -1;
  return 2;
}

bool ImagesOverlap(const PanelView& a, const PanelView& b) {
  Eigen::Vector2d a_min = a.outline_pixel[0], a_max = a_min;
  Eigen::Vector2d b_min = b.outline_pixel[0], b_max = b_min;
  for (int k = 1; k < 4; ++k) {
    a_min = a_min.cwiseMin(a.outline_pixel[k]);
    a_max = a_max.cwiseMax(a.outline_pixel[k]);
    b_min = b_min.cwiseMin(b.outline_pixel[k]);
    b_max = b_max.cwiseMax(b.outline_pixel[k]);
  }
  return (a_min.array() <= b_max.array()).all() && (b_min.array() <= a_max.array()).all();
}

// -1: paint a first, +1: paint b first, 0: the planes do not decide.
int PlaneOrder(const PanelView& a, const PanelView& b) {
  const int b_wrt_a = SideOf(a, b);
  const int a_wrt_b = SideOf(b, a);
  if (b_wrt_a == 2 || a_wrt_b == 2) {
    // Coplanar: the faces of one plate; the printed face goes over the plate's back.
    if (a.front == b.front) return 0;
    return a.front ? 1 : -1;
  }
  // b behind a's plane, or a in front of b's: b first. And the converse. Conflicting answers
  // (each behind the other, as the outside faces of a convex corner) cannot overlap.
  const bool b_first = b_wrt_a == -1 || a_wrt_b == 1;
  const bool a_first = a_wrt_b == -1 || b_wrt_a == 1;
  if (b_first == a_first) return 0;
  return b_first ? 1 : -1;
}

}  // namespace

std::vector<PanelView> ViewPanels(const TargetModel& target, const Eigen::Matrix3d& K,
                                  const Eigen::Isometry3d& T_cam_robot,
                                  const RenderOptions& options) {
  std::vector<PanelView> views;
  for (const TargetPanel& panel : target.panels()) {
    const Eigen::Isometry3d T_cam_panel = T_cam_robot * panel.T_robot_panel;
    const Eigen::Vector3d normal = T_cam_panel.linear().col(2);
    const Eigen::Vector3d centre = T_cam_panel.translation();
    const double cos_view = -normal.dot(centre) / centre.norm();
    if (!std::isfinite(cos_view) || std::abs(cos_view) < kMinAbsCos) continue;
    PanelView view;
    view.panel = panel.index;
    view.front = cos_view > 0.0;
    if (!view.front && !options.draw_plate_edges) continue;
    view.shade = 1.0 - options.panel_shading * (1.0 - std::abs(cos_view));
    view.normal_to_camera = view.front ? normal : Eigen::Vector3d(-normal);

    const double margin = options.draw_plate_edges ? options.plate_margin_m : 0.0;
    const double half_w = 0.5 * panel.width + margin;
    const double half_h = 0.5 * panel.height + margin;
    view.outline_panel = Eigen::Vector4d(-half_w, -half_h, half_w, half_h);
    const double corner_xy[4][2] = {
        {-half_w, -half_h}, {half_w, -half_h}, {half_w, half_h}, {-half_w, half_h}};
    bool clipped = false;
    for (int k = 0; k < 4; ++k) {
      view.outline_cam[k] = T_cam_panel * Eigen::Vector3d(corner_xy[k][0], corner_xy[k][1], 0.0);
      if (!(view.outline_cam[k].z() >= options.near_clip_m)) clipped = true;
    }
    if (clipped) continue;
    for (int k = 0; k < 4; ++k) view.outline_pixel[k] = (K * view.outline_cam[k]).hnormalized();

    Eigen::Matrix3d Rt;
    Rt << T_cam_panel.linear().col(0), T_cam_panel.linear().col(1), centre;
    view.H_pixel_panel = K * Rt;
    view.distance = centre.norm();
    views.push_back(view);
  }
  return views;
}

std::vector<int> BackToFront(const std::vector<PanelView>& views) {
  const int n = static_cast<int>(views.size());
  // before[i][j]: i must be painted before j.
  std::vector<std::vector<bool>> before(n, std::vector<bool>(n, false));
  std::vector<int> pending_predecessors(n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!ImagesOverlap(views[i], views[j])) continue;
      const int order = PlaneOrder(views[i], views[j]);
      if (order == -1) {
        before[i][j] = true;
        ++pending_predecessors[j];
      } else if (order == 1) {
        before[j][i] = true;
        ++pending_predecessors[i];
      }
    }
  }
  // Kahn's topological sort, farthest first among the free quads. A cycle (which
  // non-intersecting planar quads do not form) falls back to the farthest remaining quad.
  std::vector<int> order;
  std::vector<bool> done(n, false);
  for (int step = 0; step < n; ++step) {
    int pick = -1;
    for (const bool require_free : {true, false}) {
      for (int i = 0; i < n; ++i) {
        if (done[i] || (require_free && pending_predecessors[i] > 0)) continue;
        if (pick < 0 || views[i].distance > views[pick].distance) pick = i;
      }
      if (pick >= 0) break;
    }
    done[pick] = true;
    order.push_back(pick);
    for (int j = 0; j < n; ++j) {
      if (before[pick][j]) --pending_predecessors[j];
    }
  }
  return order;
}

}  // namespace camnet::internal
