#include "camnet/world/world_camera.h"

#include <stdexcept>
#include <string>

namespace camnet {

Eigen::Isometry3d LookAtPose(const Eigen::Vector3d& position, const Eigen::Vector3d& look_at,
                             double roll) {
  const Eigen::Vector3d forward = look_at - position;
  if (forward.norm() < 1e-9) {
    throw std::invalid_argument("LookAtPose: position and look_at coincide");
  }
  const Eigen::Vector3d z = forward.normalized();
  // OpenCV's x (image right) is horizontal: forward x up, so y = z x x points down.
  const Eigen::Vector3d right = z.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-9) {
    throw std::invalid_argument("LookAtPose: a vertical optical axis has no level image rows");
  }
  const Eigen::Vector3d x = right.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_world_cam;
  R_world_cam << x, y, z;
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  T_world_cam.linear() = R_world_cam * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
  T_world_cam.translation() = position;
  return T_world_cam;
}

CameraModel DefaultWebcam() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 790.0, 790.0, 319.5, 239.5, 0.0, 0.0, 0.0, 0.0, 0.0;
  return camera;
}

const WorldCamera& FindCamera(const std::vector<WorldCamera>& cameras, int id) {
  for (const WorldCamera& camera : cameras) {
    if (camera.id == id) return camera;
  }
  throw std::out_of_range("no camera with id " + std::to_string(id));
}

}  // namespace camnet
