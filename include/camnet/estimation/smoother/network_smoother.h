#pragma once
// The camera-network smoother (docs/design.md, The seams): robot SE(2) poses, camera SE(3) poses
// and (optionally) camera intrinsics as one sparse Ceres problem with every corner's reprojection
// (or the 6-DOF T_cam_robot factors), the odometry between consecutive poses, and a prior on the
// first pose that fixes the world frame. Behind the same Estimator seam as the EKF.
//
// Use: the Estimator calls record the run (Propagate per odometry step, AddCamera when a camera
// is calibrated, Observe per later detection); Solve() optimizes the whole history and recovers
// the marginal covariances. Between solves, the estimate of new poses is their initialization
// and the covariances are the last solve's, carried forward EKF-style by odometry (they grow
// with travel, observations do not shrink them until the next solve). With
// SmootherOptions::incremental, AddCamera re-solves.
//
// Incremental use (an online session re-solving on a new camera, every few seconds or on
// request; a planner asking for marginals in between): Solve() may be called any number of
// times. The Ceres problem is kept from one solve to the next and only the residual blocks
// recorded since are added; every variable starts from its latest value (the last answer for
// what was solved, the initialization for what is new), and the pose-graph warm start, when it
// runs, moves only what is new. Cost: docs/performance.md. After a solve with covariances,
// CamerasCovariance and RobotCamerasCovariance are read from that solve's factorization until
// something new is recorded; after that, each call factors once, for the blocks asked for only.
//
// Math, solver choice and measured numbers: docs/smoother_network.md.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camnet/camera/camera_model.h"
#include "camnet/core/stamped_pose.h"
#include "camnet/estimation/estimator.h"
#include "camnet/estimation/smoother/smoother_information.h"
#include "camnet/estimation/smoother/smoother_options.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"
#include "camnet/target/target_model.h"

namespace camnet {

using IntrinsicsCovariance = Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>;

// What one Solve() did.
struct SmootherSummary {
  bool usable = false;  // Ceres ended with a usable solution (converged or hit an iteration cap)
  std::string message;  // Ceres' termination message, or why covariances are missing
  int iterations = 0;   // Levenberg-Marquardt iterations, warm-start stage included
  double initial_cost = 0.0;  // ½Σ‖r‖² of the final stage at its start
  double final_cost = 0.0;    // ... and at its end
  double solve_seconds = 0.0;
  double covariance_seconds = 0.0;
  bool covariance_ok = false;  // false: covariances kept from the previous prediction
  int num_robot_poses = 0;
  int num_cameras = 0;
  int num_corner_residuals = 0;  // 2-vector reprojection residuals
  int num_pose_residuals = 0;    // 6-DOF camera-robot residuals
  int num_odometry_residuals = 0;
  // The main stage alone (corners, or poses in pose-graph mode): its Levenberg-Marquardt
  // iterations and where its time went, for the cost per iteration (docs/performance.md).
  int main_iterations = 0;
  double main_seconds = 0.0;             // Ceres' total for the stage
  double main_evaluation_seconds = 0.0;  // residual and Jacobian evaluation
  double main_linear_solver_seconds = 0.0;
  // Ceres' Summary::FullReport() of the main stage: where the time went (Jacobian evaluation,
  // linear solver), the ordering, the termination. `camnet map|compare -v` prints it.
  std::string ceres_report;
  // Set when SmootherInitialization::kFilter's inner EKF refused an input and was dropped:
  // what it refused and when. The variables created after that started from odometry.
  std::string initialization_warning;
};

class NetworkSmoother final : public Estimator {
 public:
  // Starts with the robot at T_world_robot at time t_ns. robot_covariance (x, y, theta) is the
  // gauge prior on that first pose: zero holds it constant (the world frame is the first
  // pose), otherwise it must be positive definite. `target` gives every tag corner's position
  // in the robot frame; it is required in corner mode and may be nullptr in pose-graph mode.
  // Throws std::invalid_argument for invalid options, covariance or a missing target.
  NetworkSmoother(const Pose2& T_world_robot, const Mat3& robot_covariance, std::int64_t t_ns,
                  const TargetModel* target, const SmootherOptions& options = SmootherOptions());
  ~NetworkSmoother() override;
  NetworkSmoother(const NetworkSmoother&) = delete;
  NetworkSmoother& operator=(const NetworkSmoother&) = delete;

  // Records one odometry step. Throws std::invalid_argument when time goes backwards or the
  // increment or covariance is not finite.
  void Propagate(std::int64_t t_ns, const Pose2& increment,
                 const Mat3& increment_covariance) override;

  // Maps a camera from its first detection (which becomes a residual, too). In corner mode
  // `intrinsics` is required (std::invalid_argument otherwise) and is the start of the
  // refinement. The detection belongs to the pose of the latest Propagate (its time may not be
  // earlier than that). In incremental mode this re-solves.
  void AddCamera(const Observation& observation, const CameraModel* intrinsics) override;

  // Records a detection of a mapped camera, at the pose of the latest Propagate
  // (std::invalid_argument for an unmapped camera or a time before that Propagate). Nothing is
  // estimated until the next solve: the result is always `accepted` with NaN innovations.
  ObservationResult Observe(const Observation& observation) override;

  // The calibrator's 9x9 covariance of a camera's intrinsics (IntrinsicsVector order; zero rows
  // and columns for parameters it held fixed), for SmootherIntrinsics::kFreeWithPrior: the
  // prior's mean is the model given to AddCamera. May be called before or after AddCamera.
  // Throws std::invalid_argument unless it is symmetric positive semi-definite.
  void SetIntrinsicsPrior(int cam, const IntrinsicsCovariance& covariance);

  // Camera `cam` is the same physical camera as `lens_cam` under another identity (a pass of
  // it, or the camera after a move): its own pose, but its corners are projected with
  // lens_cam's intrinsics, one block for both (in the solve, the readout and the covariances).
  // Call before cam's AddCamera; lens_cam must be mapped by then (AddCamera throws
  // std::invalid_argument otherwise). Throws std::invalid_argument when cam is already mapped
  // or cam == lens_cam. Only corner mode has intrinsics to share.
  void SetSameLens(int cam, int lens_cam);

  // Replaces the starting values of the variables that have not been through a solve yet:
  // each robot pose takes the pose of `trajectory` (time-ordered) at the latest entry at or
  // before its time, each camera in `cameras` that pose, and each camera in `intrinsics` (corner
  // mode) that model. Variables given no value keep theirs. For warm starts from another
  // estimate of the same run: the filter's output, or the ground truth in simulation studies.
  // Throws std::invalid_argument for a camera that is not mapped or a non-finite value.
  void SetInitialEstimate(const std::vector<StampedPose2>& trajectory,
                          const std::map<int, Pose3>& cameras,
                          const std::map<int, CameraModel>& intrinsics = {});

  // Optimizes the whole recorded history, then (options.compute_covariance) recovers the
  // marginal covariances. Throws std::invalid_argument for kFreeWithPrior with a camera that
  // has no prior, std::runtime_error if Ceres rejects the problem.
  SmootherSummary Solve();
  // The summary of the latest Solve (default-constructed before the first).
  const SmootherSummary& LastSummary() const;

  // The Fisher information JᵀJ of the whole recorded problem (options.measurements decides
  // corners or 6-DOF factors) at the current estimate, without the robust loss and without
  // solving (smoother_information.h). The latest pose becomes a variable first, as in Solve.
  // With SetInitialEstimate at the truth this is the information behind the Cramér–Rao bound.
  // Throws std::runtime_error when the problem cannot be evaluated there (a corner behind its
  // camera).
  SmootherInformation Information();

  std::int64_t TimeNs() const override;
  Pose2 RobotPose() const override;
  Mat3 RobotCovariance() const override;
  std::vector<int> Cameras() const override;
  bool HasCamera(int cam) const override;
  Pose3 CameraPose(int cam) const override;
  Mat6 CameraCovariance(int cam) const override;
  Eigen::Matrix<double, 9, 9> RobotCameraCovariance(int cam) const override;
  // The joint covariance at the current estimate: right after a Solve with covariances, read
  // from its factorization (microseconds); once something new was recorded, one factorization
  // with these cameras ordered last (or a ceres::Covariance, for the QR / SVD algorithms).
  // Throws std::invalid_argument for an unknown camera, one that has not been through a solve
  // or one asked for twice, std::runtime_error if the covariance is rank deficient.
  Eigen::MatrixXd CamerasCovariance(const std::vector<int>& cams) const override;
  // The joint covariance of the current robot pose and these cameras (layout as
  // Estimator::RobotCamerasCovariance), exact at the current estimate as CamerasCovariance is:
  // the marginal of the latest robot pose variable and the cameras, from the same
  // factorization, carried through the odometry recorded since that pose to the current one.
  // Unlike RobotCovariance and RobotCameraCovariance (the last solve's marginals carried
  // forward), it includes what was observed since the last solve. Same exceptions as
  // CamerasCovariance.
  Eigen::MatrixXd RobotCamerasCovariance(const std::vector<int>& cams) const override;

  // The camera model as currently estimated (the given one when intrinsics are fixed).
  CameraModel Intrinsics(int cam) const;
  // Its 9x9 marginal covariance from the last solve (zero rows / columns for fixed entries;
  // all zero when intrinsics are fixed or before the first solve).
  IntrinsicsCovariance IntrinsicsCovarianceOf(int cam) const;

  // The robot pose at every Propagate time (and the start), time-ordered: the variables
  // themselves, and in keyframe mode the odometry between keyframes with the keyframes'
  // correction spread along it by distance travelled.
  std::vector<StampedPose2> Trajectory() const;

  // Marginal 3x3 covariances of the robot poses at these times (each must be a pose variable:
  // any Propagate time in kEveryStep mode, a keyframe time in kKeyframes mode), at the current
  // estimate (one factorization with these poses ordered last). Throws std::invalid_argument for a
  // time without a variable, std::runtime_error if the covariance is rank deficient.
  std::vector<Mat3> RobotCovariances(const std::vector<std::int64_t>& times_ns);

  // Number of robot pose variables (and odometry factors + 1) so far.
  int NumRobotPoses() const;
  const SmootherOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace camnet
