#pragma once
// A camera's position seen from another camera (docs/exploration.md, "The map in its own frame"):
//   w_k = R0^T (p_k - p_0), written in world axes at the estimated R0.
// To first order in the box-plus tangents (dt, dphi) of cameras 0 and k,
//   w_k ~ w_k_est - dt_0 + Hat(p_k - p_0) dphi_0 + dt_k,
// so its covariance is J Sigma J^T with J = [-I, Hat(p_k - p_0), I, 0] over the 12 columns
// (dt0, dphi0, dtk, dphik) and Sigma the two cameras' joint covariance.

#include <Eigen/Core>

#include "camnet/geometry/types.h"

namespace camnet {

// J above, for delta = p_k - p_0 (world).
Eigen::Matrix<double, 3, 12> RelativePositionJacobian(const Vec3& delta);

}  // namespace camnet
