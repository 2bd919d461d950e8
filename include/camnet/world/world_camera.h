#pragma once
// A fixed camera of the world: where it hangs, where it looks and its lens (the simulator's
// truth, or a camera as a map estimates it). Camera frame as OpenCV (x right, y down, z forward); T_world_cam
// maps camera coordinates into the world (z up, the floor at z = 0).

#include <Eigen/Geometry>
#include <vector>

#include "camnet/camera/camera_model.h"

namespace camnet {

struct WorldCamera {
  int id = 0;
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  CameraModel camera;
};

// The pose of a camera at `position` whose optical axis points at `look_at`
// with the image rows level (the camera x axis horizontal), then turned by
// `roll` (rad) about the optical axis. Throws std::invalid_argument when the
// two points coincide or the axis is vertical (no level row direction).
Eigen::Isometry3d LookAtPose(const Eigen::Vector3d& position, const Eigen::Vector3d& look_at,
                             double roll = 0.0);

// A 640x480 webcam like the paper's: fx = fy = 790 px (about 44 deg
// horizontal field of view), principal point at the image centre, no
// distortion.
CameraModel DefaultWebcam();

// The camera with id `id`; throws std::out_of_range if there is none.
const WorldCamera& FindCamera(const std::vector<WorldCamera>& cameras, int id);

}  // namespace camnet
