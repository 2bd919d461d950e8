#include "camnet/estimation/smoother/pose3_prior_factor.h"

#include <ceres/autodiff_cost_function.h>

#include "camnet/estimation/smoother/parameter_blocks.h"

namespace camnet {

ceres::CostFunction* Pose3PriorFactor::Create(const Pose3& mean, const Mat6& sqrt_information) {
  return new ceres::AutoDiffCostFunction<Pose3PriorFactor, kResidualSize, kPose3BlockSize>(
      new Pose3PriorFactor(mean, sqrt_information));
}

}  // namespace camnet
