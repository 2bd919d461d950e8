#pragma once
// Whatever in the world can hide the target from a camera (walls of a floor
// plan). The target's own plates are handled by the visibility model.

#include <Eigen/Core>

namespace camnet {

class Occluder {
 public:
  virtual ~Occluder() = default;
  // True when the straight segment between two world points is blocked.
  // Must be thread-safe (it is const and called from the render threads).
  virtual bool Blocks(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world) const = 0;
};

}  // namespace camnet
