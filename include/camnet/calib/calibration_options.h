#pragma once
// Settings of the single-camera calibrator and of the per-detection pose estimator. Every field
// has a unit and a reason; Validate() says which value is wrong. YAML loading lives in
// calibration_config.h.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "camnet/camera/camera_model.h"

namespace camnet {

// How the unit-weight covariance (J^T J)^-1 of a least-squares fit becomes a covariance in
// physical units.
enum class CovarianceScaling {
  // Multiply by the a-posteriori residual variance s^2 = sum(r^2) / (m - n). Honest for real
  // images: the detector's noise is unknown, and model misfit (unmodelled distortion, a
  // bent board) shows up as larger residuals and hence larger standard deviations.
  kResidualVariance,
  // Multiply by the known corner noise sigma^2 (pixel_sigma_px). Right when the noise is known
  // (simulated data), and steadier than s^2 for a single image with few points.
  kKnownPixelSigma,
};

struct CalibrationOptions {
  // Which distortion coefficients (k1, k2, p1, p2, k3) are estimated; the others stay at 0.
  // Only k1 by default: the robot's target covers the middle of the image, where k2, k3 and the
  // tangential terms move the corners by hundredths of a pixel and are not determined (freed,
  // they wander to values that bend the image corners by tens of pixels; see corner_std_px).
  // A chessboard brought into the image corners supports all five.
  std::array<bool, 5> free_distortion = {true, false, false, false, false};
  // Robust loss on each corner's residual (px): Huber with this scale; <= 0 means plain least
  // squares. 1 px keeps 0.3 px detection noise quadratic and caps a misdetected corner.
  double huber_scale_px = 1.0;
  // A patch view needs this many points for its homography (and an image for its pose): 4 is
  // the algebraic minimum, 8 leaves redundancy against noise.
  int min_points_per_view = 8;
  // Levenberg-Marquardt iterations of the refinement.
  int max_iterations = 100;

  CovarianceScaling covariance_scaling = CovarianceScaling::kResidualVariance;
  double pixel_sigma_px = 0.3;  // corner noise (px), used by kKnownPixelSigma

  // --- Degeneracy tests: refuse rather than return intrinsics the data cannot determine. ---
  // Zhang's system V b = 0 (zhang_intrinsics.h): refuse when sigma4 / sigma1 is below this, i.e.
  // the system is numerically rank deficient: fewer than two views, or exactly parallel planes.
  // It cannot be a noise-level test: with noise, sigma4 of parallel planes rises to the noise
  // (0.005-0.03 at 0.3 px), while two plane orientations 40 degrees apart, as the paper target
  // shows a camera 2.2 m away, have a noise-free sigma4 / sigma1 of only 0.003 and still give the
  // focal length to 1.5 %. Noisy degenerate sets are caught by the covariance tests below.
  double min_zhang_relative_sigma4 = 1e-6;
  // Refuse when the planes seen span less than this angle (degrees, CalibrationConditioning::
  // plane_orientation_spread_deg). Zhang's constraints come from the plane orientations only
  // (h1 = K r1, h2 = K r2: translations do not enter), so parallel planes leave the intrinsics
  // undetermined however many are seen; this tests that geometry directly, where the noisy
  // sigma4 above cannot, and the covariance tests below let a lucky noise draw through (One-panel
  // translation in front of the near test camera: focal std 9-150 % over 10 draws, one under
  // the 10 % limit). The paper's minimal case, two panels 40-80 degrees apart, spans far more.
  double min_plane_orientation_spread_deg = 5.0;
  // After refinement, from the intrinsics' covariance: refuse when the standard deviation of fx
  // or fy exceeds this fraction of the focal length, ... (Simulated with 0.3 px noise at 2.2 m
  // range: Rotation-only 1-1.5 %, Stationary 1.5-4.5 %, One-panel translation 30-200 %.)
  double max_relative_focal_std = 0.10;
  // ... or that of cx or cy exceeds this fraction of the focal length (an angle, radians; the
  // same runs: 1-2 %, 2-4.5 %, 15-300 %).
  double max_principal_point_std = 0.10;
  // ... or, when > 0, the projection of a ray through an image corner is uncertain by more than
  // this (px, 1 sigma, all intrinsics and distortion together): too little of the image is
  // covered for the chosen distortion model. 0 (the default) only reports it
  // (CalibrationConditioning::corner_std_px): the paper's manoeuvres keep the target in the
  // image centre, so the corners are always extrapolated (10-60 px with k1 alone at 2.2 m).
  double max_corner_std_px = 0.0;

  // Throws std::invalid_argument naming the bad field.
  void Validate() const;
};

struct PoseEstimateOptions {
  // Fewer visible target corners give no measurement (4 is the PnP minimum).
  int min_points = 8;
  // A fit whose reprojection RMS exceeds this (px) is dropped as a wrong detection.
  double max_rms_px = 2.0;
  // Robust loss scale (px) of the refinement; <= 0 means plain least squares.
  double huber_scale_px = 0.0;
  // Tag outliers (EstimateTargetPose only): when the fit's RMS exceeds max_rms_px, the tag with
  // the largest reprojection RMS is dropped and the fit redone, at most this many times (a
  // wrong id or displaced corners spoil one tag, not the image; docs/reliability.md). 0: the
  // image is refused at once.
  int max_outlier_tags = 2;
  int max_iterations = 50;
  // The EKF wants a steady measurement noise: by default the known corner sigma, not the
  // residual variance of one image's few dozen points.
  CovarianceScaling covariance_scaling = CovarianceScaling::kKnownPixelSigma;
  double pixel_sigma_px = 0.3;  // px
  // When set, the intrinsics' uncertainty (9x9, order of IntrinsicsVector, zero rows for fixed
  // parameters) is propagated into the pose covariance too: Sigma += A Sigma_K A^T with A the
  // sensitivity of the fitted pose to the intrinsics.
  std::optional<Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>> intrinsics_covariance;

  // Throws std::invalid_argument naming the bad field.
  void Validate() const;
};

}  // namespace camnet
