#pragma once
// How the simulated robot moves: SE(2) paths as "rotate, then translate"
// steps (the odometry model's step, camnet/odometry/odometry_model.h), and how
// long each step takes.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "camnet/geometry/pose2.h"

namespace camnet {

struct MotionOptions {
  double step_length_m = 0.1;      // longest translation of one step, > 0
  double speed_mps = 0.3;          // driving speed, > 0
  double turn_rate_rad_s = 0.5;    // turning speed, > 0
  double image_interval_s = 0.25;  // between images taken while standing still, > 0

  void Validate() const;  // std::invalid_argument naming the field
};

// Rotate-then-translate increments that take the robot from `start` through
// every waypoint in turn. Each leg is one turn toward the waypoint merged into
// the leg's first step, then equal straight steps no longer than
// step_length_m. Waypoints closer than 1 mm to the current position are
// skipped (no zero-length legs). The heading at the end is the last leg's.
std::vector<Pose2> StepsThroughWaypoints(const Pose2& start,
                                         const std::vector<Eigen::Vector2d>& waypoints,
                                         double step_length_m);

// The pose reached by applying `steps` to `start`.
Pose2 ApplySteps(const Pose2& start, const std::vector<Pose2>& steps);

// Time one step takes: |dtheta| / turn_rate + |d| / speed, in ns (>= 1 ns,
// so consecutive odometry records always have increasing times).
std::int64_t StepDurationNs(const Pose2& increment, const MotionOptions& options);

// Metres driven by a step (|d| of its rotate-then-translate form).
double StepDistance(const Pose2& increment);

}  // namespace camnet
