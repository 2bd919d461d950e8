#include "camnet/estimation/smoother/pose3_between_factor.h"

#include <ceres/autodiff_cost_function.h>

#include "camnet/estimation/smoother/parameter_blocks.h"

namespace camnet {

ceres::CostFunction* Pose3BetweenFactor::Create(const Pose3& T_i_j, const Mat6& sqrt_information) {
  return new ceres::AutoDiffCostFunction<Pose3BetweenFactor, kResidualSize, kPose3BlockSize,
                                         kPose3BlockSize>(
      new Pose3BetweenFactor(T_i_j, sqrt_information));
}

}  // namespace camnet
