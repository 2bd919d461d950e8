#pragma once
// The one residual of calibration and pose estimation: a target point's predicted pixel minus
// the detected one,
//   r = pi(K, d; R_cam_target p_target + t_cam_target) - uv_observed   (px),
// with pi the OpenCV rad-tan projection of CameraModel::Project. The pose block is
// [t_cam_target (3), q_cam_target (4, Eigen order x y z w)] under
// ProductManifold<EuclideanManifold<3>, EigenQuaternionManifold>: a left perturbation like the
// ⊞ convention of camnet/geometry/pose3.h, but with half the rotation vector as its tangent (see
// CovarianceFromCeresTangent there). Pose covariances are therefore computed from analytic
// Jacobians in (dt, dphi) (pose_estimator.cpp), never read from this block's tangent space.

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camnet/camera/camera_model.h"

namespace camnet::calib_internal {

inline constexpr int kPoseBlockSize = 7;
using PoseManifold =
    ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>;

// [t, q] of T_cam_target.
inline Eigen::Matrix<double, 7, 1> PoseToBlock(const Eigen::Isometry3d& T) {
  Eigen::Matrix<double, 7, 1> block;
  block.head<3>() = T.translation();
  block.tail<4>() = Eigen::Quaterniond(T.linear()).normalized().coeffs();
  return block;
}

inline Eigen::Isometry3d BlockToPose(const double* block) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(block[0], block[1], block[2]);
  T.linear() =
      Eigen::Quaterniond(block[6], block[3], block[4], block[5]).normalized().toRotationMatrix();
  return T;
}

class TargetPointReprojection {
 public:
  TargetPointReprojection(const Eigen::Vector3d& p_target, const Eigen::Vector2d& uv_observed)
      : p_target_(p_target), uv_observed_(uv_observed) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* pose, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_cam_target(pose);
    const Eigen::Map<const Eigen::Quaternion<T>> q_cam_target(pose + 3);
    const Eigen::Matrix<T, 3, 1> p_cam = q_cam_target * p_target_.cast<T>() + t_cam_target;
    T uv[2];
    // A point behind the camera has no projection: reject the step that put it there.
    if (!CameraModel::Project(intrinsics, p_cam.data(), uv)) return false;
    residual[0] = uv[0] - T(uv_observed_.x());
    residual[1] = uv[1] - T(uv_observed_.y());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_target,
                                     const Eigen::Vector2d& uv_observed) {
    return new ceres::AutoDiffCostFunction<TargetPointReprojection, 2, kNumIntrinsics,
                                           kPoseBlockSize>(
        new TargetPointReprojection(p_target, uv_observed));
  }

 private:
  Eigen::Vector3d p_target_;
  Eigen::Vector2d uv_observed_;
};

}  // namespace camnet::calib_internal
