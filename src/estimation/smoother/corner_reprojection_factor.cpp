#include "camnet/estimation/smoother/corner_reprojection_factor.h"

#include <ceres/autodiff_cost_function.h>

#include "camnet/estimation/smoother/parameter_blocks.h"

namespace camnet {

ceres::CostFunction* CornerReprojectionFactor::Create(const Vec3& p_robot, const Vec2& uv_observed,
                                                      const Mat2& sqrt_information) {
  return new ceres::AutoDiffCostFunction<CornerReprojectionFactor, kResidualSize, kPose3BlockSize,
                                         kPose2BlockSize, kNumIntrinsics>(
      new CornerReprojectionFactor(p_robot, uv_observed, sqrt_information));
}

}  // namespace camnet
