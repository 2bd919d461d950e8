#pragma once
// The seam between the pipeline / explorer and a back-end (docs/design.md, The seams): the online
// EKF and the Ceres smoother both implement Estimator, and callers never know which one they talk
// to.
//
// Conventions shared by every implementation:
//   - the robot pose is SE(2) (x, y, theta) on the floor; its covariance is 3x3 in (x, y, theta);
//   - a camera pose is T_world_cam; its covariance is 6x6 in the project's box-plus tangent
//     (dt, dphi), T [+] xi = (t + dt, Exp(dphi) R), ordered (x, y, z, rx, ry, rz) — whatever the
//     back-end's internal parameterization is;
//   - measurements are z = T_cam_robot with a covariance in the same tangent (calib's
//     RelativePoseMeasurement).

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "camnet/core/relative_pose_measurement.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

struct CameraModel;
struct ImageObservation;

// One detection handed to a back-end. The EKF uses only the relative-pose measurement; the
// smoother also wants the raw corners, so the image observation can ride along. The pointer is
// borrowed: it must outlive the call, and a back-end that keeps the corners copies them.
struct Observation {
  RelativePoseMeasurement measurement;
  const ImageObservation* image = nullptr;  // optional; nullptr when only the pose is known
  // The part of measurement.covariance that every measurement of this camera shares (the
  // calibration's intrinsics error: one error per camera, not per image), in the same tangent.
  // Zero when unknown. Back-ends that treat C_w as independent noise ignore it; the EKF can
  // model it as a constant error of the camera instead (EkfOptions::shared_error).
  Mat6 shared_covariance = Mat6::Zero();
};

// What a back-end did with one observation, so the pipeline can log innovations and gating.
struct ObservationResult {
  int cam = -1;
  std::int64_t t_ns = 0;
  // False when the observation was gated out (it then left the estimate untouched).
  bool accepted = false;
  // Squared Mahalanobis distance r^T S^-1 r of the innovation; NaN for a back-end that does not
  // compute innovations online (the smoother).
  double chi2 = std::numeric_limits<double>::quiet_NaN();
  // r = z [-] h(X) before the update: (translation difference in m, Log(R_z R_h^T) in rad).
  Vec6 innovation = Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
  // L^-1 r with S = L L^T: zero mean, identity covariance when the filter is consistent.
  Vec6 whitened_innovation = Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
};

class Estimator {
 public:
  virtual ~Estimator() = default;

  // Moves the robot by `increment` (the pose at t_ns seen from the previous pose) with
  // covariance `increment_covariance` (3x3 in (dx, dy, dtheta), e.g. from
  // OdometryModel::IncrementCovariance). t_ns is the time at the end of the increment and may
  // not go backwards.
  virtual void Propagate(std::int64_t t_ns, const Pose2& increment,
                         const Mat3& increment_covariance) = 0;

  // Puts camera observation.measurement.cam into the map, initialized from its first
  // measurement (which is consumed: do not Observe it again), taken at the current time or,
  // after HoldRobotPose(cam) returned true, at the held pose's time. `intrinsics` is optional
  // (nullptr): back-ends that refine intrinsics start from it, the EKF ignores it. Throws
  // std::invalid_argument if the camera is already mapped.
  virtual void AddCamera(const Observation& observation, const CameraModel* intrinsics) = 0;

  // Delayed placement. The pipeline calls HoldRobotPose(cam) at the time of camera cam's first
  // detection, before the camera can be measured (its calibration has just started). A
  // back-end that can place a camera from a past robot pose keeps the current one and returns
  // true; AddCamera for cam must then carry the measurement from that time, places the camera
  // from the held pose and releases it, and the detections since can update the current robot.
  // The EKF clones the robot pose into its state (stochastic cloning); the default declines.
  virtual bool HoldRobotPose(int cam) {
    static_cast<void>(cam);
    return false;
  }
  // Drops a held pose that will not be used (no-op when none is held for cam).
  virtual void ReleaseRobotPose(int cam) { static_cast<void>(cam); }

  // Uses one detection of an already mapped camera (std::invalid_argument otherwise).
  virtual ObservationResult Observe(const Observation& observation) = 0;

  // Time of the latest propagation (ns).
  virtual std::int64_t TimeNs() const = 0;

  // Current robot pose T_world_robot and its 3x3 covariance in (x, y, theta).
  virtual Pose2 RobotPose() const = 0;
  virtual Mat3 RobotCovariance() const = 0;

  // Ids of the mapped cameras, in the order they were added.
  virtual std::vector<int> Cameras() const = 0;
  virtual bool HasCamera(int cam) const = 0;

  // T_world_cam of a mapped camera and its 6x6 covariance in the box-plus tangent. Throw
  // std::invalid_argument for an unknown camera.
  virtual Pose3 CameraPose(int cam) const = 0;
  virtual Mat6 CameraCovariance(int cam) const = 0;

  // Joint 9x9 covariance of the robot (x, y, theta; rows 0-2) and one camera (box-plus tangent;
  // rows 3-8): what an explorer needs to predict how informative a visit would be.
  virtual Eigen::Matrix<double, 9, 9> RobotCameraCovariance(int cam) const = 0;

  // Joint covariance of several cameras' poses, 6n x 6n: block (i, j) is the cross covariance
  // of cams[i] and cams[j] in the box-plus tangent, and the diagonal blocks are
  // CameraCovariance. A run's cameras are correlated through the drift of the robot that
  // placed them; a consistency check of the whole map needs these cross terms. Throws
  // std::invalid_argument for an unknown camera.
  virtual Eigen::MatrixXd CamerasCovariance(const std::vector<int>& cams) const = 0;

  // Joint covariance of the current robot pose and several cameras, (3 + 6n) x (3 + 6n): rows
  // 0-2 the robot (x, y, theta), rows 3 + 6i .. 8 + 6i cams[i] in the box-plus tangent, every
  // cross term included. What a planner needs to score a path past several cameras at once.
  // The default assembles it from RobotCovariance, RobotCameraCovariance and
  // CamerasCovariance (exact for a back-end whose three answers come from one joint
  // covariance, as the EKF's do); a back-end that can recover just these blocks more cheaply
  // overrides it. Throws std::invalid_argument for an unknown camera or one asked for twice.
  virtual Eigen::MatrixXd RobotCamerasCovariance(const std::vector<int>& cams) const {
    const int n = static_cast<int>(cams.size());
    Eigen::MatrixXd joint(3 + 6 * n, 3 + 6 * n);
    joint.topLeftCorner<3, 3>() = RobotCovariance();
    joint.bottomRightCorner(6 * n, 6 * n) = CamerasCovariance(cams);
    for (int i = 0; i < n; ++i) {
      const Eigen::Matrix<double, 3, 6> P_rc =
          RobotCameraCovariance(cams[i]).topRightCorner<3, 6>();
      joint.block<3, 6>(0, 3 + 6 * i) = P_rc;
      joint.block<6, 3>(3 + 6 * i, 0) = P_rc.transpose();
    }
    return joint;
  }
};

}  // namespace camnet
