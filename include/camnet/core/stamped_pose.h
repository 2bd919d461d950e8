#pragma once
// Poses with the time they hold at (int64 nanoseconds, as in every file the project writes).

#include <cstdint>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

// The robot on the floor at t_ns: T_world_robot in SE(2).
struct StampedPose2 {
  std::int64_t t_ns = 0;
  Pose2 pose;
};

// A body in space at t_ns: T_world_body in SE(3) (e.g. a TUM trajectory line).
struct StampedPose3 {
  std::int64_t t_ns = 0;
  Pose3 T_world_body = Pose3::Identity();
};

}  // namespace camnet
