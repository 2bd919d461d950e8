#include "camnet/estimation/smoother/pose2_prior_factor.h"

#include <ceres/autodiff_cost_function.h>

#include "camnet/estimation/smoother/parameter_blocks.h"

namespace camnet {

ceres::CostFunction* Pose2PriorFactor::Create(const Pose2& mean, const Mat3& sqrt_information) {
  return new ceres::AutoDiffCostFunction<Pose2PriorFactor, kResidualSize, kPose2BlockSize>(
      new Pose2PriorFactor(mean, sqrt_information));
}

}  // namespace camnet
