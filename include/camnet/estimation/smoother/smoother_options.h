#pragma once
// Settings of the camera-network smoother (network_smoother.h). Every field has a unit and a
// reason; Validate() names the first bad one. The measured case for the defaults (solver,
// ordering, initialization) is in docs/smoother_network.md.

#include <array>

#include "camnet/camera/camera_model.h"

namespace camnet {

// What ties a camera to the robot.
enum class SmootherMeasurements {
  // Every detected corner's reprojection (the raw data; cameras' intrinsics can be refined).
  // Observations that arrive without their corners fall back to the 6-DOF factor.
  kCorners,
  // The 6-DOF T_cam_robot factor per detection with the calibrator's covariance: about 36x
  // fewer residuals, no intrinsics, for speed (the pose-graph mode).
  kRelativePoses,
};

// Which robot poses are variables.
enum class SmootherRobotPoses {
  // One SE(2) variable per odometry step that moved (a zero step shares its predecessor's).
  kEveryStep,
  // Variables only where a camera saw the robot and wherever the robot travelled
  // keyframe_distance_m or turned keyframe_angle_rad since the last one; the odometry between
  // two keyframes is composed into one factor with the composed covariance.
  kKeyframes,
};

// What happens to each camera's [fx, fy, cx, cy, k1, k2, p1, p2, k3] (corner mode only).
enum class SmootherIntrinsics {
  kFixed,  // held at the model given to AddCamera
  kFree,   // the entries selected by free_intrinsics are estimated with no prior
  // As kFree, plus a Gaussian prior from the per-camera calibration
  // (NetworkSmoother::SetIntrinsicsPrior); entries with zero prior variance stay fixed.
  kFreeWithPrior,
};

// Where new variables start.
enum class SmootherInitialization {
  // Dead reckoning from the previous pose; a camera is placed by its first measurement.
  kOdometry,
  // As kOdometry, but a pose where an already placed camera sees the robot is reset to what
  // that camera's measurement says (a filter without covariances): keeps dead-reckoning drift
  // from piling up over long runs.
  kOdometryRelocalized,
  // The estimate of a paper EKF (ekf/ekf.h) run alongside on the same inputs.
  kFilter,
};

enum class SmootherLoss {
  kNone,
  kHuber,   // quadratic within the scale, linear beyond
  kCauchy,  // log(1 + s²): stronger down-weighting of gross outliers
};

// The linear solver inside Levenberg-Marquardt.
enum class SmootherLinearSolver {
  kSparseNormalCholesky,       // Ceres SPARSE_NORMAL_CHOLESKY with SuiteSparse (CHOLMOD)
  kSparseSchur,                // Ceres SPARSE_SCHUR with SuiteSparse, automatic elimination order
  kEigenSparseNormalCholesky,  // SPARSE_NORMAL_CHOLESKY with Eigen's SimplicialLDLT
};

// How the marginal covariances are recovered.
enum class SmootherCovarianceAlgorithm {
  // One sparse Cholesky factorization (CHOLMOD) of JᵀJ with the blocks asked for ordered last,
  // then only the dense corner of the factor that holds them is inverted. As fast as one
  // solver iteration; the factorization of a solve is kept, so later questions about the
  // same estimate are answered from it.
  kSparseCholesky,
  // ceres::Covariance:
  kSparseQrSuiteSparse,  // SPARSE_QR with SuiteSparseQR
  kSparseQrEigen,        // SPARSE_QR with Eigen's SparseQR (slower; no SuiteSparse needed)
  kDenseSvd,             // DENSE_SVD: small problems only (O(n³)), robust to near-singularity
};

struct SmootherOptions {
  SmootherMeasurements measurements = SmootherMeasurements::kCorners;
  SmootherRobotPoses robot_poses = SmootherRobotPoses::kEveryStep;
  // kKeyframes: a new keyframe once the robot has driven this far (m, > 0) ...
  double keyframe_distance_m = 1.0;
  // ... or turned this much (rad, > 0) since the last keyframe.
  double keyframe_angle_rad = 0.5;

  SmootherIntrinsics intrinsics = SmootherIntrinsics::kFixed;
  // Entries (IntrinsicsVector order) that kFree / kFreeWithPrior may move. k3 is off by
  // default, as in the calibrator: it trades off against k1, k2 unless corners reach the image
  // corners.
  std::array<bool, kNumIntrinsics> free_intrinsics = {true, true, true, true, true,
                                                      true, true, true, false};

  // Corner detection noise (px, 1 sigma, isotropic): each corner residual is e / sigma.
  double pixel_sigma_px = 0.3;
  // Robust loss on each corner (scale in px: the loss is quadratic up to about this error).
  // 1 px is ~3 sigma of the default noise: Gaussian data is barely touched, a misdetected
  // corner is capped.
  SmootherLoss corner_loss = SmootherLoss::kHuber;
  double corner_loss_scale_px = 1.0;
  // Robust loss on each 6-DOF factor, scale in whitened units (sqrt of chi-square).
  SmootherLoss pose_loss = SmootherLoss::kNone;
  double pose_loss_scale = 3.0;

  // The odometry model gives a singular covariance for in-place turns (no translation noise)
  // and straight drives (no lateral noise); these floors (1 sigma per factor, m and rad) keep
  // every odometry factor's information finite. They are far below the model's noise of any
  // real step (2 cm per metre, 2 deg per 90 deg).
  double odometry_min_sigma_m = 1e-4;
  double odometry_min_sigma_rad = 1e-4;

  SmootherInitialization initialization = SmootherInitialization::kOdometryRelocalized;
  // With kOdometry / kOdometryRelocalized: the first solve starts every variable that
  // SetInitialEstimate did not set from the chordal relaxation of the camera-network pose graph
  // (rotations of every pose and camera at once, then translations), which does not depend on
  // how far dead reckoning drifted before the loops closed. Later solves start from their
  // predecessor's answer, except one that places a new camera (which can close a loop): it
  // starts from the relaxation again. Off: the first solve starts from the initialization
  // above, and every later one from its predecessor's answer.
  bool chordal_start = true;
  // Corner mode: solve the 6-DOF pose graph (the whole graph) first and start the corner
  // problem from its answer, on the first solve and on every solve that places a new camera.
  // The pose graph is smooth and cheap, and brings a drifted initialization within the reach of
  // the reprojection residuals (which fail for corners behind a camera; a node left with such a
  // corner is re-placed from that camera's measurement, estimation/smoother/smoother_start.h).
  bool pose_graph_warm_start = true;

  SmootherLinearSolver linear_solver = SmootherLinearSolver::kSparseNormalCholesky;
  // Ordering: Ceres picks the elimination order (CHOLMOD's approximate minimum degree for the
  // Cholesky solvers, an independent set of robot poses first for Schur); Ceres 2.1 offers no
  // nested dissection.
  int max_iterations = 100;            // Levenberg-Marquardt iterations per solve (>= 1)
  double function_tolerance = 1e-10;   // relative cost decrease that ends a solve (> 0)
  double parameter_tolerance = 1e-10;  // relative step size that ends a solve (> 0)
  int num_threads = 1;                 // Jacobian evaluation / linear algebra threads (>= 1)

  // After each solve, the marginal covariances of every camera pose (and intrinsics when
  // free), of the latest robot pose, and of their robot-camera cross terms.
  bool compute_covariance = true;
  SmootherCovarianceAlgorithm covariance_algorithm = SmootherCovarianceAlgorithm::kSparseCholesky;

  // Incremental mode (exploration): AddCamera re-solves warm-started, so the covariances the
  // explorer reads include every camera mapped so far. Solve() re-solves on demand either way.
  bool incremental = false;

  // Throws std::invalid_argument naming the bad field.
  void Validate() const;
};

}  // namespace camnet
