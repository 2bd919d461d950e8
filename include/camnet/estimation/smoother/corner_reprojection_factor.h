#pragma once
// Reprojection of one target corner seen by one camera: the smoother's pixel-level factor.
//
// Blocks: camera = [t_wc, q_wc] of T_world_cam (7), robot = [x, y, θ] of T_world_robot (3),
// intrinsics = [fx, fy, cx, cy, k1, k2, p1, p2, k3] (9, camera/camera_model.h).
// Constant: the corner p_robot in the robot frame (from the target model), the observed pixel
// ũ (OpenCV convention).
// Prediction:
//   p_world = Rz(θ) p_robot + (x, y, 0)
//   p_cam   = R_wcᵀ (p_world − t_wc)
//   u       = CameraModel::Project(intrinsics, p_cam)
// Error: e = u − ũ (pixels). Residual r = U e with UᵀU = Λ = Σ_px⁻¹ (for isotropic corner
// noise σ, U = I/σ). A robust loss, if any, is chosen where the problem is built, so that the
// same factor serves least squares and robust refinement.
// A corner that ends up behind the camera (z <= 0) makes the evaluation fail, which Ceres
// treats as an invalid step and retries with a smaller trust region.
//
// Two cost functions compute the same residual: Create() with the closed-form Jacobian of
// EvaluateWithJacobians (what the smoother solves with, about 10x cheaper than automatic
// differentiation of 19 parameters), and CreateAutoDiff(), the automatic differentiation of
// operator(), kept as the reference the closed form is tested against. The derivation of the
// closed form is in docs/smoother.md ("The corner Jacobian").

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camnet/camera/camera_model.h"
#include "camnet/estimation/smoother/factor_math.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/types.h"

namespace ceres {
class CostFunction;
}

namespace camnet {

class CornerReprojectionFactor {
 public:
  static constexpr int kResidualSize = 2;

  // p_robot: the corner in the robot frame (m); uv_observed: the detected pixel;
  // sqrt_information: U of the pixel error (1/px).
  CornerReprojectionFactor(const Vec3& p_robot, const Vec2& uv_observed,
                           const Mat2& sqrt_information)
      : p_robot_(p_robot), uv_observed_(uv_observed), sqrt_information_(sqrt_information) {}

  // The raw (unwhitened) error e; false when the corner is not in front of the camera.
  template <typename T>
  bool Error(const T* camera, const T* robot, const T* intrinsics, T* error) const {
    const Eigen::Matrix<T, 3, 1> p_world =
        factor_math::YawQuaternion(robot[2]) * p_robot_.cast<T>() +
        factor_math::LiftedTranslation(robot);
    const Eigen::Matrix<T, 3, 1> p_cam =
        factor_math::Rotation(camera).conjugate() * (p_world - factor_math::Translation(camera));
    T uv[2];
    if (!CameraModel::Project(intrinsics, p_cam.data(), uv)) return false;
    error[0] = uv[0] - T(uv_observed_.x());
    error[1] = uv[1] - T(uv_observed_.y());
    return true;
  }

  template <typename T>
  bool operator()(const T* camera, const T* robot, const T* intrinsics, T* residual) const {
    T error[kResidualSize];
    if (!Error(camera, robot, intrinsics, error)) return false;
    Whiten<kResidualSize>(sqrt_information_, error, residual);
    return true;
  }

  // The whitened residual and, for each non-null pointer, its Jacobian with respect to the
  // ambient block (row-major 2x7, 2x3, 2x9), in closed form. The Jacobian of the quaternion is
  // that of the very formula operator() evaluates (Eigen's rotation by the conjugate), so it
  // matches automatic differentiation in all four components, not only along the unit sphere.
  // False (outputs untouched) when the corner is not in front of the camera.
  bool EvaluateWithJacobians(const double* camera, const double* robot, const double* intrinsics,
                             double* residual, double* J_camera, double* J_robot,
                             double* J_intrinsics) const;

  // A cost function with blocks (camera: 7, robot: 3, intrinsics: 9) and the closed-form
  // Jacobian; the caller owns it.
  static ceres::CostFunction* Create(const Vec3& p_robot, const Vec2& uv_observed,
                                     const Mat2& sqrt_information);
  // The same residual with Ceres' automatic differentiation: the reference for tests.
  static ceres::CostFunction* CreateAutoDiff(const Vec3& p_robot, const Vec2& uv_observed,
                                             const Mat2& sqrt_information);

 private:
  const Vec3 p_robot_;
  const Vec2 uv_observed_;
  const Mat2 sqrt_information_;
};

}  // namespace camnet
