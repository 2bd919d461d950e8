#include "camnet/estimation/ekf/relative_pose_model.h"

#include "camnet/geometry/pose3.h"
#include "camnet/geometry/rpy.h"
#include "camnet/geometry/so3.h"

namespace camnet {

Pose3 PredictRelativePose(const Pose2& T_world_robot, const Vec6& cam_xyz_rpy) {
  return Inverse(FromXyzRpy(cam_xyz_rpy)) * Lift(T_world_robot);
}

RelativePoseJacobians PredictRelativePoseJacobians(const Pose2& T_world_robot,
                                                   const Vec6& cam_xyz_rpy) {
  // h = (R_c^T (t_r - p), R_c^T R_r). Robot: t_r moves in the floor plane, and a heading change
  // is the world rotation Exp(d e_z), seen in the camera as R_c^T e_z. Camera: R(rpy + d) ~=
  // Exp(E d) R, which rotates t_h by -R_c^T [E d]x (t_r - p) = R_c^T [t_r - p]x E d and R_h by
  // Exp(-R_c^T E d).
  const Mat3 Rt = RotationFromRpy(cam_xyz_rpy.tail<3>()).transpose();
  const Mat3 E = RpyRateToLeftTangent(cam_xyz_rpy.tail<3>());
  const Vec3 t_r(T_world_robot.x, T_world_robot.y, 0.0);
  const Vec3 d = t_r - cam_xyz_rpy.head<3>();

  RelativePoseJacobians J;
  J.robot.setZero();
  J.robot.block<3, 2>(0, 0) = Rt.leftCols<2>();
  J.robot.block<3, 1>(3, 2) = Rt.col(2);
  J.camera.setZero();
  J.camera.block<3, 3>(0, 0) = -Rt;
  J.camera.block<3, 3>(0, 3) = Rt * Hat(d) * E;
  J.camera.block<3, 3>(3, 3) = -Rt * E;
  return J;
}

Vec6 CameraFromRelativePose(const Pose2& T_world_robot, const Pose3& T_cam_robot) {
  return ToXyzRpy(Lift(T_world_robot) * Inverse(T_cam_robot));
}

CameraFromRelativePoseJacobians CameraFromRelativePoseJacobian(const Pose2& T_world_robot,
                                                               const Pose3& T_cam_robot) {
  // T_world_cam = (R_r R_z^T, t_r - R_r R_z^T t_z). First on the box-plus tangent of
  // T_world_cam: a heading change d rotates everything about e_z, so the camera position moves
  // by d e_z x (p - t_r) and its rotation by Exp(d e_z); z [+] nu gives
  // R_wc Exp(-nu_phi)... = Exp(-R_wc nu_phi) R_wc and p - R_wc nu_t - R_wc [t_z]x nu_phi.
  // Then to roll-pitch-yaw with E^-1 on the rotation rows.
  const Pose3 T_world_cam = Lift(T_world_robot) * Inverse(T_cam_robot);
  const Mat3 R_wc = T_world_cam.linear();
  const Vec3 t_r(T_world_robot.x, T_world_robot.y, 0.0);
  const Vec3 lever = T_world_cam.translation() - t_r;
  const Mat3 E_inv = LeftTangentToRpyRate(RpyFromRotation(R_wc));

  CameraFromRelativePoseJacobians J;
  J.robot.setZero();
  J.robot(0, 0) = 1.0;
  J.robot(1, 1) = 1.0;
  J.robot.block<3, 1>(0, 2) = Vec3::UnitZ().cross(lever);
  J.robot.block<3, 1>(3, 2) = E_inv.col(2);
  J.measurement.setZero();
  J.measurement.block<3, 3>(0, 0) = -R_wc;
  J.measurement.block<3, 3>(0, 3) = -R_wc * Hat(T_cam_robot.translation());
  J.measurement.block<3, 3>(3, 3) = -E_inv * R_wc;
  return J;
}

Mat6 MeasurementTangentToCameraFrameError(const Pose3& T_cam_robot) {
  // Delta * z = (Exp(phi) R_z, Exp(phi) t_z + dt) ~= (Exp(phi) R_z, t_z + dt - [t_z]x phi), so
  // b = (dt - [t_z]x phi, phi) and dt = b_t + [t_z]x b_phi.
  Mat6 N = Mat6::Identity();
  N.block<3, 3>(0, 3) = Hat(T_cam_robot.translation());
  return N;
}

Mat6 CameraFrameErrorToWorldTangent(const Pose3& T_world_cam) {
  // T_world_cam * Delta = (R Exp(phi), t + R dt) = (Exp(R phi) R, t + R dt).
  Mat6 J = Mat6::Zero();
  J.block<3, 3>(0, 0) = T_world_cam.linear();
  J.block<3, 3>(3, 3) = T_world_cam.linear();
  return J;
}

}  // namespace camnet
