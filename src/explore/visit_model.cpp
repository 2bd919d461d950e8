#include "camnet/explore/visit_model.h"

#include <vector>

#include "camnet/calib/pose_estimator.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "camnet/world/visibility.h"

namespace camnet {

Pose3 PredictVisitMeasurement(const Pose2& T_world_robot, const Pose3& T_world_cam) {
  return Compose(Inverse(T_world_cam), Lift(T_world_robot));
}

// With R = R_world_cam and p = t_robot - t_cam (world):
//   robot (dx, dy) moves t_z by R^T (dx, dy, 0); d(theta) turns R_z by Exp(R^T e_z dtheta);
//   camera dt moves t_z by -R^T dt; dphi turns R_z by Exp(-R^T dphi) and moves t_z by
//   R^T Hat(p) dphi.
VisitJacobians VisitMeasurementJacobians(const Pose2& T_world_robot, const Pose3& T_world_cam) {
  const Mat3 Rt = T_world_cam.linear().transpose();
  const Vec3 p = Vec3(T_world_robot.x, T_world_robot.y, 0.0) - T_world_cam.translation();
  VisitJacobians J;
  J.robot.setZero();
  J.robot.block<3, 1>(0, 0) = Rt.col(0);
  J.robot.block<3, 1>(0, 1) = Rt.col(1);
  J.robot.block<3, 1>(3, 2) = Rt.col(2);
  J.camera.setZero();
  J.camera.block<3, 3>(0, 0) = -Rt;
  J.camera.block<3, 3>(0, 3) = Rt * Hat(p);
  J.camera.block<3, 3>(3, 3) = -Rt;
  return J;
}

Pose3 PlaceCamera(const Pose2& T_world_robot, const Pose3& T_cam_robot) {
  return Compose(Lift(T_world_robot), Inverse(T_cam_robot));
}

// With T_world_cam = (R, t) = Lift(r) z^-1 and q = R t_z (the robot's offset from the camera,
// world axes): z's dt moves the camera by -R dt; z's dphi turns it by Exp(-R dphi) and moves it
// by -Hat(q) R dphi; the robot's (dx, dy) move it along; d(theta) turns it about the robot's
// vertical axis: dphi = e_z dtheta, dt = Hat(q) e_z dtheta.
PlacementJacobians PlaceCameraJacobians(const Pose2& T_world_robot, const Pose3& T_cam_robot) {
  const Pose3 T_world_cam = PlaceCamera(T_world_robot, T_cam_robot);
  const Mat3 R = T_world_cam.linear();
  const Vec3 q = R * T_cam_robot.translation();
  PlacementJacobians J;
  J.robot.setZero();
  J.robot(0, 0) = 1.0;
  J.robot(1, 1) = 1.0;
  J.robot.block<3, 1>(0, 2) = Hat(q) * Vec3::UnitZ();
  J.robot(5, 2) = 1.0;
  J.measurement.setZero();
  J.measurement.block<3, 3>(0, 0) = -R;
  J.measurement.block<3, 3>(0, 3) = -Hat(q) * R;
  J.measurement.block<3, 3>(3, 3) = -R;
  return J;
}

std::optional<VisitNoise> PredictVisitNoise(
    const CameraModel& camera,
    const std::optional<Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>>&
        intrinsics_covariance,
    const TargetModel& target, const Pose3& T_cam_robot, double pixel_sigma_px) {
  // The tags the camera would decode (the simulator's visibility rules, no walls).
  const VisibilityModel visibility(target, VisibilityOptions{});
  WorldCamera at_origin;
  at_origin.camera = camera;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> pixels;
  for (const ProjectedTag& tag : visibility.Visible(at_origin, T_cam_robot)) {
    const std::array<Eigen::Vector3d, 4> corners = target.CornersInRobot(tag.tag_id);
    for (int k = 0; k < 4; ++k) {
      points.push_back(corners[k]);
      pixels.push_back(tag.corners[k]);
    }
  }
  PoseEstimateOptions options;
  options.pixel_sigma_px = pixel_sigma_px;
  const std::optional<TargetPoseEstimate> pixels_only =
      EstimatePose(camera, points, pixels, options);
  if (!pixels_only) return std::nullopt;
  VisitNoise noise;
  noise.points = pixels_only->num_points;
  noise.per_image = pixels_only->covariance;
  if (intrinsics_covariance) {
    options.intrinsics_covariance = intrinsics_covariance;
    const std::optional<TargetPoseEstimate> with = EstimatePose(camera, points, pixels, options);
    if (with) {
      noise.shared = with->covariance - pixels_only->covariance;
      noise.shared = (0.5 * (noise.shared + noise.shared.transpose())).eval();
    }
  }
  return noise;
}

}  // namespace camnet
