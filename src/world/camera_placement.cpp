#include "camnet/world/camera_placement.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace camnet {
namespace {

void CheckRange(double lo, double hi, const char* name) {
  if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) {
    throw std::invalid_argument(std::string("CameraPlacement: ") + name +
                                " range must satisfy 0 < min <= max");
  }
}

}  // namespace

void CameraPlacement::Validate() const {
  CheckRange(height_min_m, height_max_m, "height");
  CheckRange(standoff_min_m, standoff_max_m, "standoff");
  if (!(look_at_height_m >= 0.0) || !(look_at_height_m < height_min_m)) {
    throw std::invalid_argument("CameraPlacement: look_at_height_m must be in [0, height_min_m)");
  }
  lens.Validate();
  if (!(focal_jitter >= 0.0 && focal_jitter < 0.5)) {
    throw std::invalid_argument("CameraPlacement: focal_jitter must be in [0, 0.5)");
  }
  if (!(principal_jitter_px >= 0.0)) {
    throw std::invalid_argument("CameraPlacement: principal_jitter_px must be >= 0");
  }
  if (!(k1_max >= k1_min) || !(k2_max_abs >= 0.0) || !(tangential_max_abs >= 0.0)) {
    throw std::invalid_argument("CameraPlacement: distortion ranges are empty");
  }
}

WorldCamera PlaceCamera(int id, const Eigen::Vector2d& node, const CameraPlacement& p,
                      std::mt19937_64& rng, const FloorPlan* plan) {
  p.Validate();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  // Draw everything up front, in a fixed order, so the camera's lens does not
  // depend on how many azimuths the plan made us try.
  const double height = between(p.height_min_m, p.height_max_m);
  const double standoff = between(p.standoff_min_m, p.standoff_max_m);
  const double azimuth0 = between(0.0, 2.0 * std::numbers::pi);
  WorldCamera cam;
  cam.id = id;
  cam.camera = p.lens;
  const double f = 1.0 + between(-p.focal_jitter, p.focal_jitter);
  cam.camera.params[kIndexFx] = p.lens.fx() * f;
  cam.camera.params[kIndexFy] = p.lens.fy() * f * (1.0 + between(-0.005, 0.005));
  cam.camera.params[kIndexCx] =
      p.lens.cx() + between(-p.principal_jitter_px, p.principal_jitter_px);
  cam.camera.params[kIndexCy] =
      p.lens.cy() + between(-p.principal_jitter_px, p.principal_jitter_px);
  cam.camera.params[kIndexK1] = between(p.k1_min, p.k1_max);
  cam.camera.params[kIndexK2] = between(-p.k2_max_abs, p.k2_max_abs);
  cam.camera.params[kIndexP1] = between(-p.tangential_max_abs, p.tangential_max_abs);
  cam.camera.params[kIndexP2] = between(-p.tangential_max_abs, p.tangential_max_abs);
  cam.camera.params[kIndexK3] = 0.0;

  constexpr int kTries = 36;
  for (int k = 0; k < kTries; ++k) {
    const double azimuth = azimuth0 + k * 2.0 * std::numbers::pi / kTries;
    const Eigen::Vector2d spot =
        node + standoff * Eigen::Vector2d(std::cos(azimuth), std::sin(azimuth));
    if (plan != nullptr && (!plan->IsFree(spot) || plan->SegmentBlocked(spot, node))) continue;
    cam.T_world_cam = LookAtPose(Eigen::Vector3d(spot.x(), spot.y(), height),
                                 Eigen::Vector3d(node.x(), node.y(), p.look_at_height_m));
    return cam;
  }
  throw std::runtime_error("PlaceCamera: no free spot with a clear view of node " +
                           std::to_string(id) + " at (" + std::to_string(node.x()) + ", " +
                           std::to_string(node.y()) + ")");
}

}  // namespace camnet
