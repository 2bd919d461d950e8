#pragma once
// The 6-DOF camera–robot factor of the smoother's pose-graph mode: one detection's metric
// measurement z = T_cam_robot (calib's RelativePoseMeasurement) tying a camera pose to a robot
// pose, the paper's EKF measurement as a factor.
//
// Blocks: camera = [t_wc, q_wc] of T_world_cam (7), robot = [x, y, θ] of T_world_robot (3).
// Prediction (the EKF's h(X)):
//   h = T_world_cam⁻¹ · Lift(T_world_robot)
//   R_h = R_wcᵀ Rz(θ),   t_h = R_wcᵀ ((x, y, 0) − t_wc)
// Error, camnet's ⊟ (geometry/pose3.h), the tangent in which z's covariance is given:
//   e = z ⊟ h = ( t_z − t_h ,  Log(R_z R_hᵀ) )
// If z = h_true ⊞ ν with ν ~ N(0, Σ_z), then e = ν at the true state, so U = chol(Σ_z⁻¹)
// (SqrtInformationFromCovariance(measurement.covariance)) whitens it.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camnet/estimation/smoother/factor_math.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/types.h"

namespace ceres {
class CostFunction;
}

namespace camnet {

class CameraRobotPoseFactor {
 public:
  static constexpr int kResidualSize = 6;

  // T_cam_robot: the measurement z. sqrt_information: U of the error e above.
  CameraRobotPoseFactor(const Pose3& T_cam_robot, const Mat6& sqrt_information)
      : t_cam_robot_(T_cam_robot.translation()),
        q_cam_robot_(Eigen::Quaterniond(T_cam_robot.linear()).normalized()),
        sqrt_information_(sqrt_information) {}

  // The raw (unwhitened) error e.
  template <typename T>
  void Error(const T* camera, const T* robot, T* error) const {
    const Eigen::Quaternion<T> q_cam_world = factor_math::Rotation(camera).conjugate();
    const Eigen::Quaternion<T> q_predicted = q_cam_world * factor_math::YawQuaternion(robot[2]);
    const Eigen::Matrix<T, 3, 1> t_predicted =
        q_cam_world * (factor_math::LiftedTranslation(robot) - factor_math::Translation(camera));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> error_translation(error);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> error_rotation(error + 3);
    error_translation = t_cam_robot_.cast<T>() - t_predicted;
    error_rotation = factor_math::RotationVectorFromQuaternion<T>(q_cam_robot_.cast<T>() *
                                                                  q_predicted.conjugate());
  }

  template <typename T>
  bool operator()(const T* camera, const T* robot, T* residual) const {
    T error[kResidualSize];
    Error(camera, robot, error);
    Whiten<kResidualSize>(sqrt_information_, error, residual);
    return true;
  }

  // An autodiff cost function with blocks (camera: 7, robot: 3); the caller owns it.
  static ceres::CostFunction* Create(const Pose3& T_cam_robot, const Mat6& sqrt_information);

 private:
  const Vec3 t_cam_robot_;
  const Eigen::Quaterniond q_cam_robot_;
  const Mat6 sqrt_information_;
};

}  // namespace camnet
