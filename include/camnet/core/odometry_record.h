#pragma once
// One odometry reading, as the robot reports it and as odometry.csv stores it.

#include <cstdint>

#include "camnet/geometry/pose2.h"

namespace camnet {

// The increment measured since the previous record's time, in the previous robot frame
// (rotate, then translate: camnet/odometry/odometry_model.h). A run's first record has a zero
// increment: it marks the time of the initial pose.
struct OdometryRecord {
  std::int64_t t_ns = 0;
  Pose2 increment;
};

}  // namespace camnet
