#pragma once
// Tuning of the paper's EKF. Parsing YAML into it belongs to the config/pipeline code; the
// filter only checks that the values make sense.

#include <string>

namespace camnet {

// The 99.9 % quantile of the chi-square distribution with 6 degrees of freedom: a correct
// detection is gated out about once in a thousand.
inline constexpr double kChi2Dof6Quantile999 = 22.4577;

struct EkfOptions {
  // Mahalanobis gate on a detection's innovation, r^T S^-1 r (dimensionless, chi-square with 6
  // degrees of freedom when the filter is consistent). Larger lets more through; +infinity
  // disables gating. Must be > 0.
  double gate_chi2 = kChi2Dof6Quantile999;

  // First-estimate Jacobians (Huang, Mourikis & Roumeliotis 2008; the OpenVINS default):
  // evaluate every camera's measurement Jacobian at its estimate when it was added, and the
  // robot's at its propagated estimate, instead of at the latest estimates. The plain EKF of the
  // paper (false) gains spurious information about the unobservable global x, y, yaw through
  // Jacobians taken at ever-changing points and becomes overconfident; docs/ekf.md has the
  // numbers. Innovations always use the latest estimate.
  bool first_estimate_jacobians = true;

  // A camera whose pitch is within this |cos(pitch)| of +-90 deg (it looks straight down or up)
  // cannot be held in roll-pitch-yaw: its roll and yaw variances grow as 1/cos^2(pitch) and
  // lose all precision. AddCamera refuses such a camera with a clear error. The default,
  // 1e-7, is about 2e-5 deg from vertical. Must be in [1e-9, 1).
  double min_cos_pitch = 1e-7;

  // Relative tolerance when checking that input covariances (odometry increment, Cω) are
  // symmetric: |C - C^T| <= tol * max|C|. Must be in [0, 1).
  double symmetry_tolerance = 1e-9;

  // Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

}  // namespace camnet
