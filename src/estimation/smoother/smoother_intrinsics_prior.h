#pragma once
// Gaussian prior on a camera's intrinsics block [fx, fy, cx, cy, k1, k2, p1, p2, k3] from its
// per-camera calibration: the joint problem may move the intrinsics, but only as far as the
// calibration images allow (SmootherIntrinsics::kFreeWithPrior).
//
// Error e = k - k_cal over the free entries S (the calibrator's positive-variance entries that
// the options leave free). Residual r = U e_S with UᵀU = (Σ_SS)⁻¹: Σ restricted to S, then
// inverted, is the marginal information of those entries, which is what the calibration says
// about them when the others are held at their calibrated values. Fixed entries get zero rows
// and columns (they are held constant by the block's manifold anyway).
// The factor is linear, so its Jacobian is exactly U, written analytically.

#include <array>

#include <ceres/sized_cost_function.h>

#include "camnet/camera/camera_model.h"
#include "camnet/estimation/smoother/network_smoother.h"

namespace camnet::smoother_internal {

class IntrinsicsPriorFactor final
    : public ceres::SizedCostFunction<kNumIntrinsics, kNumIntrinsics> {
 public:
  // Throws std::invalid_argument when Σ_SS is not positive definite.
  IntrinsicsPriorFactor(const IntrinsicsVector& mean, const IntrinsicsCovariance& covariance,
                        const std::array<bool, kNumIntrinsics>& free);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // U as a full 9x9 matrix (zero rows / columns outside S).
  const IntrinsicsCovariance& SqrtInformation() const { return sqrt_information_; }

 private:
  IntrinsicsVector mean_;
  IntrinsicsCovariance sqrt_information_;
};

}  // namespace camnet::smoother_internal
