// Construction, propagation, augmentation and the Estimator read-out of the EKF. The update
// lives in ekf_update.cpp.

#include "camnet/estimation/ekf/ekf.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "camnet/estimation/ekf/relative_pose_model.h"
#include "camnet/geometry/pose3.h"
#include "estimation/ekf/covariance_check.h"

namespace camnet {

namespace {

constexpr int kR = EkfState::kRobotSize;
constexpr int kC = EkfState::kCameraSize;

const EkfOptions& Validated(const EkfOptions& options) {
  options.Validate();
  return options;
}

}  // namespace

Ekf::Ekf(const Pose2& T_world_robot, const Mat3& robot_covariance, std::int64_t t_ns,
         const EkfOptions& options)
    : options_(Validated(options)), state_(T_world_robot, robot_covariance, t_ns) {}

void Ekf::Propagate(std::int64_t t_ns, const Pose2& increment, const Mat3& increment_covariance) {
  if (t_ns < state_.t_ns_) {
    throw std::invalid_argument("Ekf::Propagate: time goes backwards (" + std::to_string(t_ns) +
                                " ns < " + std::to_string(state_.t_ns_) + " ns)");
  }
  if (!std::isfinite(increment.x) || !std::isfinite(increment.y) ||
      !std::isfinite(increment.theta)) {
    throw std::invalid_argument("Ekf::Propagate: increment is not finite");
  }
  CheckCovariance(increment_covariance, "Ekf::Propagate: increment covariance",
                  options_.symmetry_tolerance);

  const Pose2& robot = state_.robot_;
  const Pose2 predicted = Compose(robot, increment);
  Mat3 F = ComposeJacobianLeft(robot, increment);
  const Mat3 G = ComposeJacobianRight(robot, increment);
  if (options_.first_estimate_jacobians) {
    // dF/dtheta of the position is [-dy, dx] of the step; taken between the two propagated
    // (first) estimates, it maps the global-frame null space at one first estimate onto the
    // next, as the true system does. Without updates in between this is the plain F.
    const Pose2& previous = state_.robot_first_estimate_;
    F(0, 2) = -(predicted.y - previous.y);
    F(1, 2) = predicted.x - previous.x;
  }
  auto P = state_.MutableCovariance();
  const int n = state_.Dim();
  const int m = n - kR;

  // Only the robot rows and columns change: the map block is untouched, so this is O(n).
  if (m > 0) {
    const Eigen::MatrixXd P_robot_map = F * P.block(0, kR, kR, m);
    P.block(0, kR, kR, m) = P_robot_map;
    P.block(kR, 0, m, kR) = P_robot_map.transpose();
  }
  const Mat3 P_rr =
      F * P.topLeftCorner<kR, kR>() * F.transpose() + G * increment_covariance * G.transpose();
  P.topLeftCorner<kR, kR>() = 0.5 * (P_rr + P_rr.transpose());

  state_.robot_ = predicted;
  state_.robot_first_estimate_ = predicted;
  state_.t_ns_ = t_ns;
}

void Ekf::CheckMeasurementCovariance(const RelativePoseMeasurement& z, const char* where) const {
  CheckCovariance(
      z.covariance,
      std::string(where) + ": covariance of camera " + std::to_string(z.cam) + "'s measurement",
      options_.symmetry_tolerance);
  if (!z.T_cam_robot.matrix().allFinite()) {
    throw std::invalid_argument(std::string(where) + ": T_cam_robot of camera " +
                                std::to_string(z.cam) + " is not finite");
  }
}

void Ekf::AddCamera(const Observation& observation, const CameraModel* /*intrinsics*/) {
  AugmentCamera(observation.measurement);
}

void Ekf::AugmentCamera(const RelativePoseMeasurement& z) {
  if (state_.FindCamera(z.cam) != nullptr) {
    throw std::invalid_argument("Ekf::AugmentCamera: camera " + std::to_string(z.cam) +
                                " is already in the map");
  }
  CheckMeasurementCovariance(z, "Ekf::AugmentCamera");

  const Vec6 xyz_rpy = CameraFromRelativePose(state_.robot_, z.T_cam_robot);
  if (std::abs(std::cos(xyz_rpy[4])) < options_.min_cos_pitch) {
    throw std::runtime_error(
        "Ekf::AugmentCamera: camera " + std::to_string(z.cam) + " has pitch " +
        std::to_string(xyz_rpy[4]) +
        " rad, too close to +-90 deg for the roll-pitch-yaw state (EkfOptions::min_cos_pitch)");
  }
  const CameraFromRelativePoseJacobians J =
      CameraFromRelativePoseJacobian(state_.robot_, z.T_cam_robot);

  // Cross-covariances with everything through the robot (the measurement noise is independent
  // of the state): P_new,others = G_r P_r,others, computed before the state grows.
  const int n_old = state_.Dim();
  const Eigen::MatrixXd P_new_others = J.robot * state_.Covariance().topRows(kR);
  const Mat3 P_rr = state_.RobotCovariance();
  const Mat6 P_new_new = J.robot * P_rr * J.robot.transpose() +
                         J.measurement * z.covariance * J.measurement.transpose();

  const int o = state_.AppendCamera(z.cam, xyz_rpy);
  auto P = state_.MutableCovariance();
  P.block(o, 0, kC, n_old) = P_new_others;
  P.block(0, o, n_old, kC) = P_new_others.transpose();
  P.block<kC, kC>(o, o) = 0.5 * (P_new_new + P_new_new.transpose());
}

std::vector<int> Ekf::Cameras() const {
  std::vector<int> ids;
  ids.reserve(state_.Cameras().size());
  for (const EkfCamera& camera : state_.Cameras()) ids.push_back(camera.cam);
  return ids;
}

Pose3 Ekf::CameraPose(int cam) const { return FromXyzRpy(state_.Camera(cam).xyz_rpy); }

Mat6 Ekf::CameraCovariance(int cam) const {
  const EkfCamera& camera = state_.Camera(cam);
  const Mat6 T = XyzRpyToTangent(camera.xyz_rpy);
  return T * state_.CameraCovarianceXyzRpy(cam) * T.transpose();
}

Eigen::Matrix<double, 9, 9> Ekf::RobotCameraCovariance(int cam) const {
  const EkfCamera& camera = state_.Camera(cam);
  const auto P = state_.Covariance();
  const int o = camera.offset;
  Eigen::Matrix<double, 9, 9> joint;
  joint.topLeftCorner<kR, kR>() = P.topLeftCorner<kR, kR>();
  joint.topRightCorner<kR, kC>() = P.block<kR, kC>(0, o);
  joint.bottomLeftCorner<kC, kR>() = P.block<kC, kR>(o, 0);
  joint.bottomRightCorner<kC, kC>() = P.block<kC, kC>(o, o);
  Eigen::Matrix<double, 9, 9> J = Eigen::Matrix<double, 9, 9>::Identity();
  J.bottomRightCorner<kC, kC>() = XyzRpyToTangent(camera.xyz_rpy);
  return J * joint * J.transpose();
}

}  // namespace camnet
