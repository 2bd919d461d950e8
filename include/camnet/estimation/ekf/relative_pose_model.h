#pragma once
// The paper's measurement model and its inverse, with analytic Jacobians.
//
// State blocks: the robot r = (x, y, theta) and a camera c = (x, y, z, roll, pitch, yaw) of
// T_world_cam (Z-Y-X angles, rpy.h). Measurement z = T_cam_robot, perturbed on the project's
// box-plus tangent: z [+] nu = (t_z + nu_t, Exp(nu_phi) R_z).
//
//   h(r, c) = FromXyzRpy(c)^-1 * Lift(r)                     (prediction of z)
//   g(r, z) = ToXyzRpy(Lift(r) * z^-1)                       (camera pose from one z)
//
// The update's innovation is z [-] h: differences live on SO(3), so nothing degenerates when a
// camera's pitch (or the relative pitch) approaches +-90 deg. Derivations: docs/ekf.md.

#include <Eigen/Core>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

// h(r, c): the predicted T_cam_robot.
Pose3 PredictRelativePose(const Pose2& T_world_robot, const Vec6& cam_xyz_rpy);

// H = d(h(X [+] dX) [-] h(X)) / dX, split into the two blocks it touches.
struct RelativePoseJacobians {
  Eigen::Matrix<double, 6, 3> robot;  // w.r.t. (x, y, theta)
  Mat6 camera;                        // w.r.t. (x, y, z, roll, pitch, yaw)
};
RelativePoseJacobians PredictRelativePoseJacobians(const Pose2& T_world_robot,
                                                   const Vec6& cam_xyz_rpy);

// g(r, z): the camera's (x, y, z, roll, pitch, yaw) implied by the robot pose and one
// measurement.
Vec6 CameraFromRelativePose(const Pose2& T_world_robot, const Pose3& T_cam_robot);

// G_r = dg/dr and G_z = dg/d nu (nu on z's box-plus tangent). Throws std::domain_error when
// the camera's pitch is at +-90 deg, where roll-pitch-yaw cannot absorb a rotation.
struct CameraFromRelativePoseJacobians {
  Eigen::Matrix<double, 6, 3> robot;  // w.r.t. (x, y, theta)
  Mat6 measurement;                   // w.r.t. (nu_t, nu_phi)
};
CameraFromRelativePoseJacobians CameraFromRelativePoseJacobian(const Pose2& T_world_robot,
                                                               const Pose3& T_cam_robot);

// A constant error of one camera's measurements as a rigid error of its frame: every z of the
// camera is Delta * T_cam_robot with Delta = (Exp(phi), dt) fixed, which no measurement can
// tell from the camera being at T_world_cam * Delta^-1. At a measurement z, Delta's (dt, phi)
// and the box-plus tangent b of z [+] b = Delta * z are related by (dt, phi) = N b with
// N = [[I, [t_z]x], [0, I]]; this returns N.
Mat6 MeasurementTangentToCameraFrameError(const Pose3& T_cam_robot);

// d(T_world_cam * (Exp(phi), dt) [-] T_world_cam) / d(dt, phi) = blockdiag(R_wc, R_wc): maps a
// camera-frame rigid error's covariance to the box-plus tangent of T_world_cam.
Mat6 CameraFrameErrorToWorldTangent(const Pose3& T_world_cam);

}  // namespace camnet
