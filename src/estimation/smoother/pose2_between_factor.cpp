#include "camnet/estimation/smoother/pose2_between_factor.h"

#include <ceres/autodiff_cost_function.h>

#include "camnet/estimation/smoother/parameter_blocks.h"

namespace camnet {

ceres::CostFunction* Pose2BetweenFactor::Create(const Pose2& T_i_j, const Mat3& sqrt_information) {
  return new ceres::AutoDiffCostFunction<Pose2BetweenFactor, kResidualSize, kPose2BlockSize,
                                         kPose2BlockSize>(
      new Pose2BetweenFactor(T_i_j, sqrt_information));
}

}  // namespace camnet
