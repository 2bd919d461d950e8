// The EKF's linearity probe: a linear shadow of the error and the per-update nonlinearity.
// Definitions and what they showed: docs/accuracy.md ("The EKF's inconsistency").

#include "camnet/estimation/ekf/ekf_linearity_probe.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "camnet/estimation/ekf/relative_pose_model.h"
#include "camnet/geometry/pose3.h"

namespace camnet {

namespace {

constexpr int kProbeRobotDim = EkfState::kRobotSize;
constexpr int kProbeCameraDim = EkfState::kCameraSize;

Vec3 RobotError(const Pose2& estimate, const Pose2& truth) {
  return Vec3(estimate.x - truth.x, estimate.y - truth.y, WrapAngle(estimate.theta - truth.theta));
}

// x^T C^-1 x for a symmetric positive definite C (NaN when it is not).
template <int N>
double Mahalanobis(const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, N>& C) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(C);
  if (llt.info() != Eigen::Success) return std::nan("");
  return x.dot(llt.solve(x));
}

}  // namespace

EkfLinearityProbe::EkfLinearityProbe(std::shared_ptr<const EkfTruth> truth)
    : truth_(std::move(truth)) {
  if (!truth_) throw std::invalid_argument("EkfLinearityProbe: no truth given");
}

Eigen::VectorXd EkfLinearityProbe::ErrorSet::Gather(const EkfState& state) const {
  Eigen::VectorXd e(state.Dim());
  e.head<kProbeRobotDim>() = robot;
  for (const EkfCamera& camera : state.Cameras()) {
    e.segment<kProbeCameraDim>(camera.offset) = cameras.at(camera.cam);
  }
  for (const EkfRobotClone& clone : state.Clones())
    e.segment<kProbeRobotDim>(clone.offset) = clones.at(clone.cam);
  return e;
}

void EkfLinearityProbe::ErrorSet::Scatter(const EkfState& state, const Eigen::VectorXd& e) {
  robot = e.head<kProbeRobotDim>();
  for (const EkfCamera& camera : state.Cameras())
    cameras[camera.cam] = e.segment<kProbeCameraDim>(camera.offset);
  for (const EkfRobotClone& clone : state.Clones())
    clones[clone.cam] = e.segment<kProbeRobotDim>(clone.offset);
}

void EkfLinearityProbe::Propagate(std::int64_t t_before, std::int64_t t_after, const Pose2& robot,
                                  const Pose2& increment) {
  const Pose2 before = truth_->RobotAt(t_before);
  const Pose2 after = truth_->RobotAt(t_after);
  const Pose2 step = Between(before, after);
  // The odometry's actual error, in the increment's coordinates the filter's G acts on.
  const Vec3 w(increment.x - step.x, increment.y - step.y, WrapAngle(increment.theta - step.theta));
  const Mat3 F = ComposeJacobianLeft(before, step);
  const Vec3 e = RobotError(robot, before);
  const Vec3 n_p =
      RobotError(Compose(robot, increment), after) - F * e - ComposeJacobianRight(before, step) * w;
  for (int i = 0; i < kSets; ++i) sets_[i].robot = F * sets_[i].robot;
  sets_[0].robot += ComposeJacobianRight(before, step) * w;
  sets_[1 + static_cast<int>(Source::kPropagation)].robot += n_p;
}

void EkfLinearityProbe::Hold(int cam, std::int64_t /*t_ns*/) {
  for (ErrorSet& set : sets_) set.clones[cam] = set.robot;
}

void EkfLinearityProbe::Release(int cam) {
  for (ErrorSet& set : sets_) set.clones.erase(cam);
}

void EkfLinearityProbe::Augment(int cam, std::int64_t t_ns, const Pose2& robot,
                                const Pose3& T_cam_robot, const Vec6& xyz_rpy, bool from_clone) {
  const Pose2 robot_true = truth_->RobotAt(t_ns);
  const Pose3 z_true = Inverse(truth_->CameraPose(cam)) * Lift(robot_true);
  const CameraFromRelativePoseJacobians J = CameraFromRelativePoseJacobian(robot_true, z_true);
  const Vec6 nu = BoxMinus(T_cam_robot, z_true);
  Vec6 e_c = xyz_rpy - TrueXyzRpyNear(truth_->CameraPose(cam), xyz_rpy);
  e_c[3] = WrapAngle(e_c[3]);
  e_c[5] = WrapAngle(e_c[5]);
  const Vec6 n_a = e_c - J.robot * RobotError(robot, robot_true) - J.measurement * nu;
  for (ErrorSet& set : sets_) {
    set.cameras[cam] = J.robot * (from_clone ? set.clones.at(cam) : set.robot);
  }
  sets_[0].cameras[cam] += J.measurement * nu;
  sets_[1 + static_cast<int>(Source::kPlacement)].cameras[cam] += n_a;
  if (from_clone) Release(cam);
  passes_[cam] = 0;
  last_cam_ = cam;
}

Eigen::VectorXd EkfLinearityProbe::ActualError(const EkfState& state) const {
  Eigen::VectorXd e(state.Dim());
  e.head<kProbeRobotDim>() = RobotError(state.Robot(), truth_->RobotAt(state.TimeNs()));
  for (const EkfCamera& camera : state.Cameras()) {
    const Vec6 truth = TrueXyzRpyNear(truth_->CameraPose(camera.cam), camera.xyz_rpy);
    Vec6 d = camera.xyz_rpy - truth;
    d[3] = WrapAngle(d[3]);
    d[5] = WrapAngle(d[5]);
    e.segment<kProbeCameraDim>(camera.offset) = d;
  }
  for (const EkfRobotClone& clone : state.Clones()) {
    e.segment<kProbeRobotDim>(clone.offset) = RobotError(clone.pose, truth_->RobotAt(clone.t_ns));
  }
  return e;
}

Eigen::VectorXd EkfLinearityProbe::ShadowError(const EkfState& state) const {
  return sets_[0].Gather(state);
}

Eigen::VectorXd EkfLinearityProbe::NonlinearPart(const EkfState& state, Source source) const {
  return sets_[1 + static_cast<int>(source)].Gather(state);
}

void EkfLinearityProbe::Update(const EkfState& state, int cam, std::int64_t t_ns,
                               const Pose3& T_cam_robot, const Vec6& r, const Mat6& L,
                               const Mat6& C, const Eigen::MatrixXd& K, bool accepted) {
  const EkfCamera& camera = state.Camera(cam);
  // At the filter's time, as its Jacobians at the truth and ActualError are.
  const Pose2 robot_true = truth_->RobotAt(state.TimeNs());
  const Vec6 cam_true = TrueXyzRpyNear(truth_->CameraPose(cam), camera.xyz_rpy);
  const Vec6 nu = BoxMinus(T_cam_robot, PredictRelativePose(robot_true, cam_true));
  const RelativePoseJacobians H = PredictRelativePoseJacobians(robot_true, cam_true);
  const Eigen::VectorXd e = ActualError(state);
  const Vec6 r_linear = nu - H.robot * e.head<kProbeRobotDim>() -
                        H.camera * e.segment<kProbeCameraDim>(camera.offset).eval();
  const Vec6 d = r - r_linear;
  Eigen::VectorXd e_s = sets_[0].Gather(state);
  const Vec6 r_shadow = nu - H.robot * e_s.head<kProbeRobotDim>() -
                        H.camera * e_s.segment<kProbeCameraDim>(camera.offset).eval();

  const auto whiten = [&L](const Vec6& v) {
    return L.triangularView<Eigen::Lower>().solve(v).squaredNorm();
  };
  EkfUpdateLinearity u;
  u.cam = cam;
  u.t_ns = t_ns;
  u.accepted = accepted;
  if (last_cam_ != cam) {
    u.first_of_pass = true;
    ++passes_[cam];
  }
  u.pass = passes_[cam];
  last_cam_ = cam;
  u.innovation_chi2 = whiten(r);
  u.linear_chi2 = whiten(r_linear);
  u.nonlinear_chi2 = whiten(d);
  u.measurement_chi2 = Mahalanobis<6>(nu, C);
  u.nonlinear_measurement_chi2 = Mahalanobis<6>(d, C);
  u.shadow_chi2 = whiten(r_shadow);
  u.heading_error_rad = e[2];
  const Vec3 p_cam = truth_->CameraPose(cam).translation();
  u.distance_m = std::hypot(p_cam.x() - robot_true.x, p_cam.y() - robot_true.y);
  updates_.push_back(u);
  if (!accepted) return;

  // The shadow takes the filter's gain, the nonlinear parts the filter's (I - K H); K d is what
  // the update's nonlinearity adds to the correction.
  e_s += K * r_shadow;
  sets_[0].Scatter(state, e_s);
  for (int i = 1; i < kSets; ++i) {
    Eigen::VectorXd delta = sets_[i].Gather(state);
    const Vec6 H_delta = H.robot * delta.head<kProbeRobotDim>() +
                         H.camera * delta.segment<kProbeCameraDim>(camera.offset);
    delta -= K * H_delta;
    if (i == 1 + static_cast<int>(Source::kUpdate)) delta += K * d;
    sets_[i].Scatter(state, delta);
  }
  pending_Kd_.head<kProbeRobotDim>() = K.topRows<kProbeRobotDim>() * d;
  pending_Kd_.tail<kProbeCameraDim>() = K.middleRows<kProbeCameraDim>(camera.offset) * d;
  pending_cam_ = cam;
}

void EkfLinearityProbe::AfterUpdate(const EkfState& state) {
  if (pending_cam_ < 0 || updates_.empty()) return;
  const int o = state.Camera(pending_cam_).offset;
  const auto P = state.Covariance();
  Eigen::Matrix<double, 9, 9> joint;
  joint.topLeftCorner<kProbeRobotDim, kProbeRobotDim>() =
      P.topLeftCorner<kProbeRobotDim, kProbeRobotDim>();
  joint.topRightCorner<kProbeRobotDim, kProbeCameraDim>() =
      P.block<kProbeRobotDim, kProbeCameraDim>(0, o);
  joint.bottomLeftCorner<kProbeCameraDim, kProbeRobotDim>() =
      P.block<kProbeCameraDim, kProbeRobotDim>(o, 0);
  joint.bottomRightCorner<kProbeCameraDim, kProbeCameraDim>() =
      P.block<kProbeCameraDim, kProbeCameraDim>(o, o);
  updates_.back().posterior_nonlinear = Mahalanobis<9>(pending_Kd_, joint);
  pending_cam_ = -1;
}

void EkfLinearityProbe::FlipPitch(int cam) {
  // e = c - c_true in both charts, and the pitch maps as +-pi - pitch in both.
  for (ErrorSet& set : sets_) set.cameras.at(cam)[4] *= -1.0;
}

EkfLinearityReport EkfLinearityProbe::Report(
    const EkfState& state, const std::map<int, Mat6>& bias_covariance_xyz_rpy) const {
  EkfLinearityReport report;
  report.updates = updates_;
  const Eigen::VectorXd e = ActualError(state);
  const Eigen::VectorXd e_s = ShadowError(state);
  Eigen::VectorXd parts[3];
  for (int i = 0; i < 3; ++i) parts[i] = sets_[1 + i].Gather(state);
  const auto P = state.Covariance();
  for (const EkfCamera& camera : state.Cameras()) {
    Mat6 C = P.block<kProbeCameraDim, kProbeCameraDim>(camera.offset, camera.offset);
    if (const auto it = bias_covariance_xyz_rpy.find(camera.cam);
        it != bias_covariance_xyz_rpy.end()) {
      C += it->second;
    }
    const auto nees = [&](const Eigen::VectorXd& v) {
      return Mahalanobis<6>(Vec6(v.segment<kProbeCameraDim>(camera.offset)), C);
    };
    report.cameras.push_back({camera.cam, nees(e), nees(e_s), nees(e - e_s), nees(parts[0]),
                              nees(parts[1]), nees(parts[2]), nees(parts[1] + parts[2])});
  }
  const Mat3 P_rr = P.topLeftCorner<kProbeRobotDim, kProbeRobotDim>();
  const auto nees = [&](const Eigen::VectorXd& v) {
    return Mahalanobis<3>(Vec3(v.head<kProbeRobotDim>()), P_rr);
  };
  report.robot = {-1,
                  nees(e),
                  nees(e_s),
                  nees(e - e_s),
                  nees(parts[0]),
                  nees(parts[1]),
                  nees(parts[2]),
                  nees(parts[1] + parts[2])};
  return report;
}

}  // namespace camnet
