#pragma once
// The measurement a planner predicts for a visit, independent of the back-end
// (docs/exploration.md, "Predicting a plan"). A camera at T_world_cam seeing the robot at the
// floor pose r measures
//   z = h(r, T_world_cam) = T_world_cam^-1 * Lift(r)            (T_cam_robot)
// on the box-plus tangent (camnet/geometry/pose3.h): z [+] nu = (t_z + nu_t, Exp(nu_phi) R_z).
// Its Jacobians are taken with respect to the seam's tangents: the robot's (x, y, theta) and
// the camera's box-plus (dt, dphi). A new camera is placed from the robot pose and its first
// measurement:
//   T_world_cam = g(r, z) = Lift(r) * z^-1.
// The measurement's noise is predicted from geometry: the target's corners projected through
// the camera's intrinsics give the pose's covariance for the pixel noise and for the
// intrinsics' uncertainty, the same computation the session applies to a real detection.

#include <optional>

#include <Eigen/Core>

#include "camnet/camera/camera_model.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"
#include "camnet/target/target_model.h"

namespace camnet {

Pose3 PredictVisitMeasurement(const Pose2& T_world_robot, const Pose3& T_world_cam);

struct VisitJacobians {
  Eigen::Matrix<double, 6, 3> robot;  // d(z)/d(x, y, theta)
  Mat6 camera;                        // d(z)/d(camera box-plus tangent)
};
VisitJacobians VisitMeasurementJacobians(const Pose2& T_world_robot, const Pose3& T_world_cam);

Pose3 PlaceCamera(const Pose2& T_world_robot, const Pose3& T_cam_robot);
struct PlacementJacobians {
  Eigen::Matrix<double, 6, 3> robot;  // d(camera tangent)/d(x, y, theta)
  Mat6 measurement;                   // d(camera tangent)/d(z's tangent)
};
PlacementJacobians PlaceCameraJacobians(const Pose2& T_world_robot, const Pose3& T_cam_robot);

// The covariance of one image's z in the box-plus tangent: `per_image` from the pixel noise
// (independent between images), `shared` from the intrinsics' uncertainty (the same error in
// every image of the camera at this geometry).
struct VisitNoise {
  Mat6 per_image = Mat6::Zero();
  Mat6 shared = Mat6::Zero();
  int points = 0;  // target corners in the image
};

// From the target's corners that project into the image at T_cam_robot. nullopt when the
// target would not give a measurement there (too few corners in view, behind the camera).
// `intrinsics_covariance` in the order of IntrinsicsVector (nullopt: known intrinsics).
std::optional<VisitNoise> PredictVisitNoise(
    const CameraModel& camera,
    const std::optional<Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>>&
        intrinsics_covariance,
    const TargetModel& target, const Pose3& T_cam_robot, double pixel_sigma_px);

}  // namespace camnet
