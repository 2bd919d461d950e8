#pragma once
// The paper's 6-DOF EKF (Rekleitis, Meger & Dudek 2006; docs/design.md) behind the Estimator
// seam: odometry propagation, camera augmentation with full cross-covariances, and the
// relative-pose update with an SO(3) innovation, Mahalanobis gating and a Joseph-form
// covariance update that costs one pass over P. Math and cost argument: docs/ekf.md.

#include <cstdint>
#include <memory>
#include <vector>

#include "camnet/core/relative_pose_measurement.h"
#include "camnet/estimation/ekf/ekf_linearity_probe.h"
#include "camnet/estimation/ekf/ekf_options.h"
#include "camnet/estimation/ekf/ekf_state.h"
#include "camnet/estimation/ekf/ekf_truth.h"
#include "camnet/estimation/estimator.h"

namespace camnet {

class Ekf final : public Estimator {
 public:
  // Starts with the robot at T_world_robot (covariance in (x, y, theta); zero is fine and fixes
  // the world frame to the first pose) at time t_ns, and no cameras. Validates the options.
  Ekf(const Pose2& T_world_robot, const Mat3& robot_covariance, std::int64_t t_ns,
      const EkfOptions& options = EkfOptions());

  // Robot <- robot o increment with the SE(2) compose Jacobians F (robot) and G (increment):
  // P_rr <- F P_rr F^T + G Q G^T, P_r,map <- F P_r,map; cameras are static. O(Dim()).
  void Propagate(std::int64_t t_ns, const Pose2& increment,
                 const Mat3& increment_covariance) override;

  // Estimator::AddCamera; the intrinsics are not part of the paper's state and are ignored.
  void AddCamera(const Observation& observation, const CameraModel* intrinsics) override;
  // Adds camera z.cam from T_world_cam = Lift(r) * (T_cam_robot)^-1 with
  // P_new,new = G_r P_rr G_r^T + G_z Cw G_z^T and P_new,others = G_r P_r,others, where r is the
  // robot, or the clone held for z.cam (HoldRobotPose; z must be from the clone's time, and
  // the clone is then marginalized). `shared_covariance` is the part of z.covariance common to
  // all the camera's measurements (EkfOptions::shared_error says what is done with it).
  // Throws std::invalid_argument for a mapped camera, a bad covariance or a measurement from
  // another time than the clone's, std::runtime_error when the camera looks (almost) straight
  // up or down (see EkfOptions::min_cos_pitch); the state is then unchanged.
  void AugmentCamera(const RelativePoseMeasurement& z,
                     const Mat6& shared_covariance = Mat6::Zero());

  // Estimator::HoldRobotPose: clones the robot (x, y, theta) into the state with its full
  // cross-covariances (the clone's rows of P are the robot's) and returns true. Throws
  // std::invalid_argument if cam is mapped or already has a clone.
  bool HoldRobotPose(int cam) override;
  // Marginalizes camera cam's clone, if any.
  void ReleaseRobotPose(int cam) override;

  // Estimator::Observe: the relative-pose update below (the raw corners are not used).
  ObservationResult Observe(const Observation& observation) override;
  // One update with z = T_cam_robot and Cw = z.covariance, less `shared_covariance` unless
  // options.shared_error is kPerMeasurement. Gated out (state untouched, counted) when
  // r^T S^-1 r > options.gate_chi2. Throws std::invalid_argument for an unmapped camera or a
  // covariance that is not symmetric positive definite.
  ObservationResult Update(const RelativePoseMeasurement& z,
                           const Mat6& shared_covariance = Mat6::Zero());

  std::int64_t TimeNs() const override { return state_.TimeNs(); }
  Pose2 RobotPose() const override { return state_.Robot(); }
  Mat3 RobotCovariance() const override { return state_.RobotCovariance(); }
  std::vector<int> Cameras() const override;
  bool HasCamera(int cam) const override { return state_.FindCamera(cam) != nullptr; }
  Pose3 CameraPose(int cam) const override;
  // The xyz-rpy block mapped to the box-plus tangent with XyzRpyToTangent, plus the camera's
  // calibration-bias covariance (SharedErrorModel::kCameraBias), which is not in P.
  Mat6 CameraCovariance(int cam) const override;
  Eigen::Matrix<double, 9, 9> RobotCameraCovariance(int cam) const override;
  Eigen::MatrixXd CamerasCovariance(const std::vector<int>& cams) const override;

  // The true state the Jacobians are evaluated at with options.truth_jacobians (required
  // then: Propagate, AugmentCamera and Update throw std::logic_error without it).
  void SetTruth(std::shared_ptr<const EkfTruth> truth) { truth_ = std::move(truth); }

  // Diagnosis only: keep an EkfLinearityProbe (the linear shadow of the error and each
  // update's nonlinearity, docs/accuracy.md) beside the filter, with the truth SetTruth gave.
  // Must come before the first camera; throws std::invalid_argument without a truth. The
  // filter's estimates and covariance are unchanged.
  void EnableLinearityProbe();
  bool HasLinearityProbe() const { return probe_ != nullptr; }
  const EkfLinearityProbe* LinearityProbe() const { return probe_.get(); }
  // The probe's records and NEES split now; throws std::logic_error without a probe.
  EkfLinearityReport LinearityReport() const;

  // Makes room for this many cameras in total, so later augmentations do not reallocate P.
  void ReserveCameras(int num_cameras) { state_.ReserveCameras(num_cameras); }

  const EkfState& State() const { return state_; }
  const EkfOptions& options() const { return options_; }
  int NumAccepted() const { return num_accepted_; }
  int NumRejected() const { return num_rejected_; }

 private:
  // Joseph-form update of P given P H^T, the gain K, S and its lower Cholesky factor L, in one
  // pass over the upper triangle.
  void JosephUpdate(const Eigen::MatrixXd& PHt, const Eigen::MatrixXd& K, const Mat6& S,
                    const Mat6& L);
  // EkfOptions::iterated_mean: the correction to the whole state that minimizes the update's
  // cost, by Gauss-Newton from the prior (h and its Jacobians at each iterate).
  Eigen::VectorXd IteratedMeanCorrection(const RelativePoseMeasurement& z, const EkfCamera& camera,
                                         const Mat6& C) const;
  // Adds dx to the state and brings each camera's angles back to roll, yaw in (-pi, pi] and
  // pitch in [-pi/2, pi/2] (flipping the sign of the pitch row / column of P when needed).
  void ApplyCorrection(const Eigen::VectorXd& dx);
  void CheckMeasurementCovariance(const RelativePoseMeasurement& z, const char* where) const;
  // What the shared part of a measurement's covariance becomes: at a placement the camera's
  // bias covariance (so it must be one itself), in an update only a part to take out.
  enum class SharedPartUse { kCameraBias, kUpdate };
  // The measurement covariance an update or augmentation uses, per options_.shared_error.
  // `where` names the caller in error messages only.
  Mat6 IndependentCovariance(const RelativePoseMeasurement& z, const Mat6& shared_covariance,
                             SharedPartUse use, const char* where) const;
  // The camera's bias covariance mapped to the box-plus tangent of its current T_world_cam.
  Mat6 BiasTangentCovariance(const EkfCamera& camera) const;
  // options_.truth_jacobians: the truth, or std::logic_error naming `where`.
  const EkfTruth& Truth(const char* where) const;
  // The true pose of `camera` as (x, y, z, roll, pitch, yaw) in the chart its estimate is in
  // (of the two roll-pitch-yaw triples of one rotation, the one nearer the estimate).
  Vec6 TrueXyzRpy(const EkfCamera& camera) const;

  EkfOptions options_;
  EkfState state_;
  std::shared_ptr<const EkfTruth> truth_;
  std::unique_ptr<EkfLinearityProbe> probe_;
  int num_accepted_ = 0;
  int num_rejected_ = 0;
};

}  // namespace camnet
