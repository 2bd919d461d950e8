#pragma once
// Geometric checks shared by TargetModel's validation and the YAML loader (which
// reports the same problems at the offending line).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "camnet/target/target_model.h"

namespace camnet::internal {

// Lengths below this (metres) count as touching, not overlapping.
inline constexpr double kGeometryTolerance = 1e-6;

// The rotation of a vertical panel whose printed face looks toward azimuth
// `facing_yaw` (radians, 0 = robot +x, pi/2 = +y): panel y is robot up, panel
// z the horizontal facing direction, panel x = y cross z (the viewer's right).
Eigen::Matrix3d VerticalPanelRotation(double facing_yaw);

// R = Rz(yaw) Ry(pitch) Rx(roll) (camnet's Z-Y-X convention), radians.
Eigen::Matrix3d RotationFromRollPitchYaw(double roll, double pitch, double yaw);

// True if a square of side `side` centred at `center` (panel frame) lies within
// the width x height panel rectangle centred at the origin.
bool SquareInsideRectangle(const Eigen::Vector2d& center, double side, double width, double height);

// True if the interiors of two axis-aligned squares overlap (touching is fine).
bool SquaresOverlap(const Eigen::Vector2d& center_a, double side_a, const Eigen::Vector2d& center_b,
                    double side_b);

// Why panels a and b intersect beyond touching along a common edge (coplanar
// overlap, or one cutting through or butting into the other), or nullopt when
// they are disjoint or only touch along an edge or at a point.
std::optional<std::string> PanelIntersection(const TargetPanel& a, const TargetPanel& b);

// Why T is not a rigid transform (orthonormal rotation with det +1, finite
// translation, last row 0 0 0 1), or nullopt.
std::optional<std::string> NonRigidReason(const Eigen::Isometry3d& T);

}  // namespace camnet::internal
