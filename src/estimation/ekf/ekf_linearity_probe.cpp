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

constexpr int kR = EkfState::kRobotSize;
constexpr int kC = EkfState::kCameraSize;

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

void EkfLinearityProbe::Propagate(std::int64_t t_before, std::int64_t t_after,
                                  const Pose2& increment) {
  const Pose2 before = truth_->RobotAt(t_before);
  const Pose2 step = Between(before, truth_->RobotAt(t_after));
  // The odometry's actual error, in the increment's coordinates the filter's G acts on.
  const Vec3 w(increment.x - step.x, increment.y - step.y, WrapAngle(increment.theta - step.theta));
  robot_ = ComposeJacobianLeft(before, step) * robot_ + ComposeJacobianRight(before, step) * w;
}

void EkfLinearityProbe::Hold(int cam, std::int64_t t_ns) {
  clones_[cam] = robot_;
  clone_times_[cam] = t_ns;
}

void EkfLinearityProbe::Release(int cam) {
  clones_.erase(cam);
  clone_times_.erase(cam);
}

void EkfLinearityProbe::Augment(int cam, std::int64_t t_ns, const Pose3& T_cam_robot,
                                bool from_clone) {
  const Pose2 robot = truth_->RobotAt(t_ns);
  const Pose3 z_true = Inverse(truth_->CameraPose(cam)) * Lift(robot);
  const CameraFromRelativePoseJacobians J = CameraFromRelativePoseJacobian(robot, z_true);
  const Vec3& source = from_clone ? clones_.at(cam) : robot_;
  cameras_[cam] = J.robot * source + J.measurement * BoxMinus(T_cam_robot, z_true);
  if (from_clone) Release(cam);
  passes_[cam] = 0;
  last_cam_ = cam;
}

Eigen::VectorXd EkfLinearityProbe::ActualError(const EkfState& state) const {
  Eigen::VectorXd e(state.Dim());
  e.head<kR>() = RobotError(state.Robot(), truth_->RobotAt(state.TimeNs()));
  for (const EkfCamera& camera : state.Cameras()) {
    const Vec6 truth = TrueXyzRpyNear(truth_->CameraPose(camera.cam), camera.xyz_rpy);
    Vec6 d = camera.xyz_rpy - truth;
    d[3] = WrapAngle(d[3]);
    d[5] = WrapAngle(d[5]);
    e.segment<kC>(camera.offset) = d;
  }
  for (const EkfRobotClone& clone : state.Clones()) {
    e.segment<kR>(clone.offset) = RobotError(clone.pose, truth_->RobotAt(clone.t_ns));
  }
  return e;
}

Eigen::VectorXd EkfLinearityProbe::ShadowError(const EkfState& state) const {
  Eigen::VectorXd e(state.Dim());
  e.head<kR>() = robot_;
  for (const EkfCamera& camera : state.Cameras()) {
    e.segment<kC>(camera.offset) = cameras_.at(camera.cam);
  }
  for (const EkfRobotClone& clone : state.Clones()) {
    e.segment<kR>(clone.offset) = clones_.at(clone.cam);
  }
  return e;
}

void EkfLinearityProbe::Update(const EkfState& state, int cam, std::int64_t t_ns,
                               const Pose3& T_cam_robot, const Vec6& r, const Mat6& L,
                               const Mat6& C, const Eigen::MatrixXd& K, bool accepted) {
  const EkfCamera& camera = state.Camera(cam);
  const Pose2 robot_true = truth_->RobotAt(t_ns);
  const Vec6 cam_true = TrueXyzRpyNear(truth_->CameraPose(cam), camera.xyz_rpy);
  const Vec6 nu = BoxMinus(T_cam_robot, PredictRelativePose(robot_true, cam_true));
  const RelativePoseJacobians H = PredictRelativePoseJacobians(robot_true, cam_true);
  const Eigen::VectorXd e = ActualError(state);
  const Vec6 r_linear =
      nu - H.robot * e.head<kR>() - H.camera * e.segment<kC>(camera.offset).eval();
  const Vec6 d = r - r_linear;
  Eigen::VectorXd e_s = ShadowError(state);
  const Vec6 r_shadow =
      nu - H.robot * e_s.head<kR>() - H.camera * e_s.segment<kC>(camera.offset).eval();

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
  u.shadow_chi2 = whiten(r_shadow);
  u.heading_error_rad = e[2];
  const Vec3 p_cam = truth_->CameraPose(cam).translation();
  u.distance_m = std::hypot(p_cam.x() - robot_true.x, p_cam.y() - robot_true.y);
  updates_.push_back(u);
  if (!accepted) return;

  // The shadow takes the filter's gain; K d is what the nonlinearity adds to the correction.
  e_s += K * r_shadow;
  robot_ = e_s.head<kR>();
  for (const EkfCamera& c : state.Cameras()) cameras_[c.cam] = e_s.segment<kC>(c.offset);
  for (const EkfRobotClone& c : state.Clones()) clones_[c.cam] = e_s.segment<kR>(c.offset);
  pending_Kd_.head<kR>() = K.topRows<kR>() * d;
  pending_Kd_.tail<kC>() = K.middleRows<kC>(camera.offset) * d;
  pending_cam_ = cam;
}

void EkfLinearityProbe::AfterUpdate(const EkfState& state) {
  if (pending_cam_ < 0 || updates_.empty()) return;
  const int o = state.Camera(pending_cam_).offset;
  const auto P = state.Covariance();
  Eigen::Matrix<double, 9, 9> joint;
  joint.topLeftCorner<kR, kR>() = P.topLeftCorner<kR, kR>();
  joint.topRightCorner<kR, kC>() = P.block<kR, kC>(0, o);
  joint.bottomLeftCorner<kC, kR>() = P.block<kC, kR>(o, 0);
  joint.bottomRightCorner<kC, kC>() = P.block<kC, kC>(o, o);
  updates_.back().posterior_nonlinear = Mahalanobis<9>(pending_Kd_, joint);
  pending_cam_ = -1;
}

void EkfLinearityProbe::FlipPitch(int cam) {
  // e = c - c_true in both charts, and the pitch maps as +-pi - pitch in both.
  cameras_.at(cam)[4] *= -1.0;
}

EkfLinearityReport EkfLinearityProbe::Report(
    const EkfState& state, const std::map<int, Mat6>& bias_covariance_xyz_rpy) const {
  EkfLinearityReport report;
  report.updates = updates_;
  const Eigen::VectorXd e = ActualError(state);
  const Eigen::VectorXd e_s = ShadowError(state);
  const auto P = state.Covariance();
  for (const EkfCamera& camera : state.Cameras()) {
    Mat6 C = P.block<kC, kC>(camera.offset, camera.offset);
    if (const auto it = bias_covariance_xyz_rpy.find(camera.cam);
        it != bias_covariance_xyz_rpy.end()) {
      C += it->second;
    }
    const Vec6 a = e.segment<kC>(camera.offset);
    const Vec6 s = e_s.segment<kC>(camera.offset);
    report.cameras.push_back(
        {camera.cam, Mahalanobis<6>(a, C), Mahalanobis<6>(s, C), Mahalanobis<6>(Vec6(a - s), C)});
  }
  const Mat3 P_rr = P.topLeftCorner<kR, kR>();
  const Vec3 a = e.head<kR>();
  const Vec3 s = e_s.head<kR>();
  report.robot = {-1, Mahalanobis<3>(a, P_rr), Mahalanobis<3>(s, P_rr),
                  Mahalanobis<3>(Vec3(a - s), P_rr)};
  return report;
}

}  // namespace camnet
