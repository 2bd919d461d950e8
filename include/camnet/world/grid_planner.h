#pragma once
// Collision-free paths through a floor plan: A* on the 8-connected grid of an
// (already inflated) plan, then shortened by line-of-sight shortcuts so the
// robot drives a few straight legs instead of a staircase.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "camnet/world/floor_plan.h"

namespace camnet {

// Waypoints from `start` to `goal` (both included) whose straight legs stay in
// free cells of `plan`, or nullopt if the goal is unreachable. Throws
// std::invalid_argument when start or goal lies in a wall cell.
std::optional<std::vector<Eigen::Vector2d>> PlanGridPath(const FloorPlan& plan,
                                                         const Eigen::Vector2d& start,
                                                         const Eigen::Vector2d& goal);

// Sum of leg lengths.
double PolylineLength(const std::vector<Eigen::Vector2d>& points);

}  // namespace camnet
