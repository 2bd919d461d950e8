// Construction, propagation, augmentation and the Estimator read-out of the EKF. The update
// lives in ekf_update.cpp.

#include "camnet/estimation/ekf/ekf.h"

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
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
  Mat3 G = ComposeJacobianRight(robot, increment);
  if (options_.truth_jacobians) {
    // The ideal filter: F's heading column is the true world-frame step, G turns by the true
    // heading.
    const EkfTruth& truth = Truth("Ekf::Propagate");
    const Pose2 before = truth.RobotAt(state_.t_ns_);
    const Pose2 after = truth.RobotAt(t_ns);
    F = ComposeJacobianLeft(before, Between(before, after));
    G = ComposeJacobianRight(before, increment);
  } else if (options_.first_estimate_jacobians && options_.first_estimate_propagation) {
    // dF/dtheta of the position is [-dy, dx] of the step; taken between the two propagated
    // (first) estimates, it maps the global-frame null space at one first estimate onto the
    // next, as the true system does. Without updates in between this is the plain F.
    const Pose2& previous = state_.robot_first_estimate_;
    F(0, 2) = -(predicted.y - previous.y);
    F(1, 2) = predicted.x - previous.x;
  }
  if (probe_) probe_->Propagate(state_.t_ns_, t_ns, robot, increment);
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

Mat6 Ekf::IndependentCovariance(const RelativePoseMeasurement& z, const Mat6& shared_covariance,
                                SharedPartUse use, const char* where) const {
  if (options_.shared_error == SharedErrorModel::kPerMeasurement) return z.covariance;
  const std::string what =
      std::string(where) + ": camera " + std::to_string(z.cam) + "'s measurement covariance";
  // At a placement the shared part becomes the bias's covariance and must be one; in an update
  // only what is left for the detection must be a covariance (the shared part may be the
  // difference of the calibration's term and its image-to-image varying part).
  if (use == SharedPartUse::kCameraBias) {
    CheckCovariance(shared_covariance, what + " (shared part)", options_.symmetry_tolerance);
  }
  const Mat6 independent = z.covariance - shared_covariance;
  CheckCovariance(independent, what + " less its shared part", options_.symmetry_tolerance);
  return 0.5 * (independent + independent.transpose());
}

void Ekf::AddCamera(const Observation& observation, const CameraModel* /*intrinsics*/) {
  AugmentCamera(observation.measurement, observation.shared_covariance);
}

bool Ekf::HoldRobotPose(int cam) {
  if (state_.FindCamera(cam) != nullptr) {
    throw std::invalid_argument("Ekf::HoldRobotPose: camera " + std::to_string(cam) +
                                " is already in the map");
  }
  const int n_old = state_.Dim();
  const int o = state_.AppendClone(cam);
  // The clone equals the robot: its rows of P are the robot's, its own block is P_rr.
  auto P = state_.MutableCovariance();
  P.block(o, 0, kR, n_old) = P.topLeftCorner(kR, n_old);
  P.block(0, o, n_old, kR) = P.block(0, 0, n_old, kR);
  P.block<kR, kR>(o, o) = P.topLeftCorner<kR, kR>();
  if (probe_) probe_->Hold(cam, state_.t_ns_);
  return true;
}

void Ekf::ReleaseRobotPose(int cam) {
  state_.RemoveClone(cam);
  if (probe_) probe_->Release(cam);
}

void Ekf::AugmentCamera(const RelativePoseMeasurement& z, const Mat6& shared_covariance) {
  if (state_.FindCamera(z.cam) != nullptr) {
    throw std::invalid_argument("Ekf::AugmentCamera: camera " + std::to_string(z.cam) +
                                " is already in the map");
  }
  CheckMeasurementCovariance(z, "Ekf::AugmentCamera");
  const Mat6 C_independent =
      IndependentCovariance(z, shared_covariance, SharedPartUse::kCameraBias, "Ekf::AugmentCamera");

  // Placed from the robot, or from the clone taken for this camera at z's time.
  const EkfRobotClone* clone = state_.FindClone(z.cam);
  if (clone != nullptr && clone->t_ns != z.t_ns) {
    throw std::invalid_argument("Ekf::AugmentCamera: camera " + std::to_string(z.cam) +
                                "'s robot pose was held at " + std::to_string(clone->t_ns) +
                                " ns, the measurement is from " + std::to_string(z.t_ns) + " ns");
  }
  const Pose2 robot = clone != nullptr ? clone->pose : state_.robot_;
  const int source = clone != nullptr ? clone->offset : EkfState::kRobotOffset;

  const Vec6 xyz_rpy = CameraFromRelativePose(robot, z.T_cam_robot);
  if (std::abs(std::cos(xyz_rpy[4])) < options_.min_cos_pitch) {
    throw std::runtime_error(
        "Ekf::AugmentCamera: camera " + std::to_string(z.cam) + " has pitch " +
        std::to_string(xyz_rpy[4]) +
        " rad, too close to +-90 deg for the roll-pitch-yaw state (EkfOptions::min_cos_pitch)");
  }
  // The ideal filter places the camera with the Jacobians at the true robot pose of z's time
  // and the true relative pose.
  Pose2 robot_linearization = robot;
  Pose3 z_linearization = z.T_cam_robot;
  if (options_.truth_jacobians) {
    const EkfTruth& truth = Truth("Ekf::AugmentCamera");
    robot_linearization = truth.RobotAt(clone != nullptr ? clone->t_ns : state_.t_ns_);
    z_linearization = Inverse(truth.CameraPose(z.cam)) * Lift(robot_linearization);
  }
  const CameraFromRelativePoseJacobians J =
      CameraFromRelativePoseJacobian(robot_linearization, z_linearization);

  // What enters P as measurement noise, and what stays outside as the camera's bias.
  Mat6 C_placement = C_independent;
  Mat6 bias = Mat6::Zero();
  if (options_.shared_error == SharedErrorModel::kCameraBiasInState) {
    C_placement = z.covariance;
  } else if (options_.shared_error == SharedErrorModel::kCameraBias) {
    const Mat6 N = MeasurementTangentToCameraFrameError(z_linearization);
    bias = N * shared_covariance * N.transpose();
    bias = 0.5 * (bias + bias.transpose()).eval();
  }

  // Cross-covariances with everything through the robot (or clone) pose the camera is placed
  // from (the measurement noise is independent of the state): P_new,others = G_r P_r,others,
  // computed before the state grows.
  const int n_old = state_.Dim();
  const Eigen::MatrixXd P_new_others = J.robot * state_.Covariance().middleRows(source, kR);
  const Mat3 P_rr = state_.Covariance().block<kR, kR>(source, source);
  const Mat6 P_new_new = J.robot * P_rr * J.robot.transpose() +
                         J.measurement * C_placement * J.measurement.transpose();

  if (probe_) {
    probe_->Augment(z.cam, clone != nullptr ? clone->t_ns : state_.t_ns_, robot, z.T_cam_robot,
                    xyz_rpy, clone != nullptr);
  }
  const int o = state_.AppendCamera(z.cam, xyz_rpy);
  state_.cameras_.back().bias_covariance = bias;
  auto P = state_.MutableCovariance();
  P.block(o, 0, kC, n_old) = P_new_others;
  P.block(0, o, n_old, kC) = P_new_others.transpose();
  P.block<kC, kC>(o, o) = 0.5 * (P_new_new + P_new_new.transpose());
  // The camera now carries everything the clone knew: marginalize it.
  if (clone != nullptr) state_.RemoveClone(z.cam);
}

const EkfTruth& Ekf::Truth(const char* where) const {
  if (!truth_) {
    throw std::logic_error(std::string(where) +
                           ": EkfOptions::truth_jacobians is set but no truth was given "
                           "(Ekf::SetTruth)");
  }
  return *truth_;
}

Vec6 TrueXyzRpyNear(const Pose3& T_world_cam, const Vec6& estimate) {
  const Vec6 a = ToXyzRpy(T_world_cam);
  // The same rotation as (roll + pi, +-pi - pitch, yaw + pi): ApplyCorrection's other chart.
  Vec6 b = a;
  b[3] = WrapAngle(a[3] + std::numbers::pi);
  b[4] = std::copysign(std::numbers::pi, a[4]) - a[4];
  b[5] = WrapAngle(a[5] + std::numbers::pi);
  const auto distance = [&estimate](const Vec6& x) {
    return std::abs(WrapAngle(x[3] - estimate[3])) + std::abs(x[4] - estimate[4]) +
           std::abs(WrapAngle(x[5] - estimate[5]));
  };
  return distance(a) <= distance(b) ? a : b;
}

Vec6 Ekf::TrueXyzRpy(const EkfCamera& camera) const {
  return TrueXyzRpyNear(truth_->CameraPose(camera.cam), camera.xyz_rpy);
}

void Ekf::EnableLinearityProbe() {
  if (state_.Dim() != EkfState::kRobotSize) {
    throw std::logic_error("Ekf::EnableLinearityProbe: must be enabled before the first camera");
  }
  probe_ = std::make_unique<EkfLinearityProbe>(truth_);
}

EkfLinearityReport Ekf::LinearityReport() const {
  if (!probe_) throw std::logic_error("Ekf::LinearityReport: no probe (EnableLinearityProbe)");
  std::map<int, Mat6> bias;
  for (const EkfCamera& camera : state_.cameras_) {
    const Mat6 T_inverse = TangentToXyzRpy(camera.xyz_rpy);
    bias[camera.cam] = T_inverse * BiasTangentCovariance(camera) * T_inverse.transpose();
  }
  return probe_->Report(state_, bias);
}

std::vector<int> Ekf::Cameras() const {
  std::vector<int> ids;
  ids.reserve(state_.Cameras().size());
  for (const EkfCamera& camera : state_.Cameras()) ids.push_back(camera.cam);
  return ids;
}

Pose3 Ekf::CameraPose(int cam) const { return FromXyzRpy(state_.Camera(cam).xyz_rpy); }

Mat6 Ekf::BiasTangentCovariance(const EkfCamera& camera) const {
  const Mat6 J = CameraFrameErrorToWorldTangent(FromXyzRpy(camera.xyz_rpy));
  return J * camera.bias_covariance * J.transpose();
}

Mat6 Ekf::CameraCovariance(int cam) const {
  const EkfCamera& camera = state_.Camera(cam);
  const Mat6 T = XyzRpyToTangent(camera.xyz_rpy);
  const Mat6 C =
      T * state_.CameraCovarianceXyzRpy(cam) * T.transpose() + BiasTangentCovariance(camera);
  return 0.5 * (C + C.transpose());
}

Eigen::MatrixXd Ekf::CamerasCovariance(const std::vector<int>& cams) const {
  const auto P = state_.Covariance();
  const int n = static_cast<int>(cams.size());
  std::vector<const EkfCamera*> cameras;
  std::vector<Mat6> T;
  for (int cam : cams) {
    cameras.push_back(&state_.Camera(cam));
    T.push_back(XyzRpyToTangent(cameras.back()->xyz_rpy));
  }
  Eigen::MatrixXd C(kC * n, kC * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      C.block<kC, kC>(kC * i, kC * j) =
          T[i] * P.block<kC, kC>(cameras[i]->offset, cameras[j]->offset) * T[j].transpose();
    }
    // Each camera's calibration bias is its own: it adds to its diagonal block only.
    C.block<kC, kC>(kC * i, kC * i) += BiasTangentCovariance(*cameras[i]);
  }
  return 0.5 * (C + C.transpose());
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
  Eigen::Matrix<double, 9, 9> C = J * joint * J.transpose();
  // The bias is independent of the robot: it adds to the camera's block only.
  C.bottomRightCorner<kC, kC>() += BiasTangentCovariance(camera);
  return 0.5 * (C + C.transpose());
}

}  // namespace camnet
