#include "camnet/estimation/smoother/camera_robot_pose_factor.h"

#include <ceres/autodiff_cost_function.h>

#include "camnet/estimation/smoother/parameter_blocks.h"

namespace camnet {

ceres::CostFunction* CameraRobotPoseFactor::Create(const Pose3& T_cam_robot,
                                                   const Mat6& sqrt_information) {
  return new ceres::AutoDiffCostFunction<CameraRobotPoseFactor, kResidualSize, kPose3BlockSize,
                                         kPose2BlockSize>(
      new CameraRobotPoseFactor(T_cam_robot, sqrt_information));
}

}  // namespace camnet
