#pragma once
// The robot's pose on the floor, SE(2) as (x, y, theta). theta is kept wrapped
// to (-pi, pi]. Lift() embeds it in SE(3) with z = 0 and a rotation about the
// world z axis, which is how the robot frame sits in the world.
//
// The Jacobians here are plain parameter derivatives of (x, y, theta) (theta
// wrapped, so they are exact away from the wrap seam), which is what the EKF's
// (x, y, theta) robot state needs.

#include <Eigen/Core>

#include "camnet/geometry/types.h"

namespace camnet {

struct Pose2 {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, in (-pi, pi]
};

// The angle equal to `angle` modulo 2 pi in (-pi, pi]. NaN/inf give NaN.
double WrapAngle(double angle);

// (x, y, theta) as a vector and back (theta wrapped).
Vec3 ToVector(const Pose2& p);
Pose2 Pose2FromVector(const Vec3& v);

// a_b o b_c: the pose of c in a, given b in a and c in b.
Pose2 Compose(const Pose2& a_b, const Pose2& b_c);
// b_a from a_b.
Pose2 Inverse(const Pose2& a_b);
// a_b = Inverse(w_a) o w_b: the pose of b seen from a.
Pose2 Between(const Pose2& w_a, const Pose2& w_b);

// SE(3) embedding: translation (x, y, 0), rotation Rz(theta).
Pose3 Lift(const Pose2& p);
// Inverse of Lift for poses that are (close to) planar: x, y of the
// translation and the heading atan2(R10, R00) of the rotation.
Pose2 ProjectToPose2(const Pose3& T);

// d(a o b)/d(x, y, theta of a).
Eigen::Matrix3d ComposeJacobianLeft(const Pose2& a, const Pose2& b);
// d(a o b)/d(x, y, theta of b).
Eigen::Matrix3d ComposeJacobianRight(const Pose2& a, const Pose2& b);
// d Inverse(a) / d a.
Eigen::Matrix3d InverseJacobian(const Pose2& a);
// d Between(w_a, w_b) / d w_a and / d w_b.
Eigen::Matrix3d BetweenJacobianFirst(const Pose2& w_a, const Pose2& w_b);
Eigen::Matrix3d BetweenJacobianSecond(const Pose2& w_a, const Pose2& w_b);
// d Lift(p) / d (x, y, theta) in the Pose3 tangent convention of pose3.h
// (translation first, left rotation perturbation).
Eigen::Matrix<double, 6, 3> LiftJacobian(const Pose2& p);

}  // namespace camnet
