#pragma once
// Tuning of the paper's EKF. Parsing YAML into it belongs to the config/pipeline code; the
// filter only checks that the values make sense.

#include <string>

namespace camnet {

// The 99.9 % quantile of the chi-square distribution with 6 degrees of freedom: a correct
// detection is gated out about once in a thousand.
inline constexpr double kChi2Dof6Quantile999 = 22.4577;

// What the filter does with the part of a measurement's covariance that every measurement of
// the camera shares (Observation::shared_covariance: the calibration's intrinsics error, the
// same in every image of that camera). docs/ekf_consistency.md has the derivation and numbers.
enum class SharedErrorModel {
  // Treat the shared part as independent noise in every update (the paper's filter): the
  // filter averages a constant error away and grows overconfident about the camera.
  kPerMeasurement,
  // The shared part is a constant rigid error of the camera frame, which no measurement can
  // tell from an error of the camera's pose: the state holds the camera pose the measurements
  // see, updates use C_w without the shared part, and the camera's reported covariance adds
  // the error's covariance (placed once, from the augmenting measurement). Exact for a
  // constant error; the bias covariance is never reduced by later detections.
  kCameraBias,
  // Like kCameraBias, but the shared part is added once to the camera's block of P at
  // augmentation (through the augmentation Jacobian). Later updates then treat it as
  // reducible and shrink it: an approximation kept for comparison.
  kCameraBiasInState,
};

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
  // With first-estimate Jacobians, also take the propagation's heading column between the
  // propagated estimates (Huang et al.'s F), which then includes every update's position
  // correction as a lever arm; false uses the step's own lever arm (the plain F).
  bool first_estimate_propagation = true;

  // The mean of an accepted update found by Gauss-Newton on the update's cost
  // |z [-] h(x)|^2 over the measurement covariance + |x - x_prior|^2 over P, relinearizing h at
  // each iterate (the iterated EKF's mean), instead of one linear step with the Jacobians
  // above. The covariance update and the gate are unchanged. One linear step falls short when
  // the point its Jacobians are taken at is far from the estimate (a camera's first estimate
  // after a long loop has moved it: docs/exploration.md); the iterated mean reaches the
  // measurement. Off by default: the paper's filter takes one step.
  bool iterated_mean = false;

  // Diagnosis only: evaluate every Jacobian (propagation, augmentation, update) at the true
  // state, which Ekf::SetTruth supplies (the "ideal EKF" of Huang, Mourikis & Roumeliotis).
  // Innovations still use the estimate. Overrides the two first-estimate switches above.
  bool truth_jacobians = false;

  // See SharedErrorModel.
  SharedErrorModel shared_error = SharedErrorModel::kCameraBias;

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
