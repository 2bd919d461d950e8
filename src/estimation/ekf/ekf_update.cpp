// The EKF's measurement update. H is zero outside the robot block (3 columns) and one camera
// block (6 columns), so everything the update needs comes from those 9 columns of P:
//   P H^T = P[:, robot] H_r^T + P[:, cam] H_c^T          (n x 6, O(n))
//   S     = H (P H^T)[touched rows] + Cw                 (6 x 6)
//   K     = P H^T S^-1                                   (n x 6, O(n))
// and the Joseph form expands into rank-6 outer products (docs/ekf.md):
//   (I - K H) P (I - K H)^T + K Cw K^T = P - K (P H^T)^T - (P H^T) K^T + K S K^T,
// added to P in one pass over its upper triangle (JosephUpdate). No n x n product, no n x n
// temporary.

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "camnet/geometry/pose3.h"

namespace camnet {

namespace {

constexpr int kRobotDim = EkfState::kRobotSize;
constexpr int kCameraDim = EkfState::kCameraSize;

// Copies the strict upper triangle of the square matrix P onto its lower triangle, tile by
// tile so both the row-wise reads and the column-wise writes stay in cache.
template <typename Matrix>
void MirrorUpperToLower(Matrix& P) {
  constexpr int kTile = 32;
  const int n = static_cast<int>(P.rows());
  for (int jb = 0; jb < n; jb += kTile) {
    const int j_end = std::min(jb + kTile, n);
    for (int ib = 0; ib <= jb; ib += kTile) {
      const int i_end = std::min(ib + kTile, n);
      for (int j = jb; j < j_end; ++j) {
        for (int i = ib; i < std::min(i_end, j); ++i) P(j, i) = P(i, j);
      }
    }
  }
}

}  // namespace

ObservationResult Ekf::Observe(const Observation& observation) {
  return Update(observation.measurement, observation.shared_covariance);
}

ObservationResult Ekf::Update(const RelativePoseMeasurement& z, const Mat6& shared_covariance) {
  const EkfCamera& camera = state_.Camera(z.cam);
  CheckMeasurementCovariance(z, "Ekf::Update");
  const Mat6 C = IndependentCovariance(z, shared_covariance, SharedPartUse::kUpdate, "Ekf::Update");
  const int o = camera.offset;
  const auto P = state_.Covariance();

  // The innovation always uses the current estimate; H uses the first estimates when asked to
  // (EkfOptions::first_estimate_jacobians), which keeps the filter from inventing information
  // about the unobservable global frame.
  const Vec6 r = BoxMinus(z.T_cam_robot, PredictRelativePose(state_.robot_, camera.xyz_rpy));
  RelativePoseJacobians H;
  if (options_.truth_jacobians) {
    H = PredictRelativePoseJacobians(Truth("Ekf::Update").RobotAt(state_.t_ns_),
                                     TrueXyzRpy(camera));
  } else if (options_.first_estimate_jacobians) {
    H = PredictRelativePoseJacobians(state_.robot_first_estimate_, camera.xyz_rpy_first_estimate);
  } else {
    H = PredictRelativePoseJacobians(state_.robot_, camera.xyz_rpy);
  }

  Eigen::MatrixXd PHt(P.rows(), kCameraDim);
  PHt.noalias() = P.leftCols<kRobotDim>() * H.robot.transpose();
  PHt.noalias() += P.middleCols<kCameraDim>(o) * H.camera.transpose();
  Mat6 S = H.robot * PHt.topRows<kRobotDim>() + H.camera * PHt.middleRows<kCameraDim>(o) + C;
  S = 0.5 * (S + S.transpose());
  const Eigen::LLT<Mat6> llt(S);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("Ekf::Update: innovation covariance of camera " +
                                std::to_string(z.cam) +
                                " is not positive definite (is the measurement covariance?)");
  }

  ObservationResult result;
  result.cam = z.cam;
  result.t_ns = z.t_ns;
  result.innovation = r;
  result.whitened_innovation = llt.matrixL().solve(r);
  result.chi2 = result.whitened_innovation.squaredNorm();
  result.accepted = result.chi2 <= options_.gate_chi2;
  if (!result.accepted) {
    ++num_rejected_;
    if (probe_) {
      probe_->Update(state_, z.cam, z.t_ns, z.T_cam_robot, r, llt.matrixL(), C, Eigen::MatrixXd(),
                     false);
    }
    return result;
  }
  ++num_accepted_;

  // K = P H^T S^-1, solved as S K^T = (P H^T)^T (S is symmetric).
  const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();
  const Eigen::VectorXd dx = options_.iterated_mean ? IteratedMeanCorrection(z, camera, C) : K * r;
  if (probe_) probe_->Update(state_, z.cam, z.t_ns, z.T_cam_robot, r, llt.matrixL(), C, K, true);
  JosephUpdate(PHt, K, S, llt.matrixL());
  if (probe_) probe_->AfterUpdate(state_);
  ApplyCorrection(dx);
  return result;
}

Eigen::VectorXd Ekf::IteratedMeanCorrection(const RelativePoseMeasurement& z,
                                            const EkfCamera& camera, const Mat6& C) const {
  // Gauss-Newton on |z [-] h(x)|^2_C + |x - x0|^2_P from dx = 0: with H_i, r_i the Jacobians
  // and innovation at x0 + dx_i, the linearized minimum is
  //   dx_{i+1} = K_i (r_i + H_i dx_i),  K_i = P H_i^T (H_i P H_i^T + C)^-1
  // (the iterated EKF's mean; its first step is the plain EKF's at the current estimate).
  // H_i touches the robot and this camera only, so each step costs what one update does.
  constexpr int kMaxIterations = 20;
  constexpr double kTolerance = 1e-10;  // on the step's largest change (m, rad)
  const auto P = state_.Covariance();
  const int o = camera.offset;
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(P.rows());
  Eigen::MatrixXd PHt(P.rows(), kCameraDim);
  for (int i = 0; i < kMaxIterations; ++i) {
    Pose2 robot = state_.robot_;
    robot.x += dx[0];
    robot.y += dx[1];
    robot.theta = WrapAngle(robot.theta + dx[2]);
    const Vec6 cam = camera.xyz_rpy + dx.segment<kCameraDim>(o);
    const RelativePoseJacobians H = PredictRelativePoseJacobians(robot, cam);
    const Vec6 r = BoxMinus(z.T_cam_robot, PredictRelativePose(robot, cam));
    PHt.noalias() = P.leftCols<kRobotDim>() * H.robot.transpose();
    PHt.noalias() += P.middleCols<kCameraDim>(o) * H.camera.transpose();
    Mat6 S = H.robot * PHt.topRows<kRobotDim>() + H.camera * PHt.middleRows<kCameraDim>(o) + C;
    S = 0.5 * (S + S.transpose());
    const Eigen::LLT<Mat6> llt(S);
    if (llt.info() != Eigen::Success) break;  // keep the last iterate
    const Vec6 v = r + H.robot * dx.head<kRobotDim>() + H.camera * dx.segment<kCameraDim>(o);
    const Eigen::VectorXd next = PHt * llt.solve(v);
    const double change = (next - dx).lpNorm<Eigen::Infinity>();
    dx = next;
    if (change < kTolerance) break;
  }
  return dx;
}

void Ekf::JosephUpdate(const Eigen::MatrixXd& PHt, const Eigen::MatrixXd& K, const Mat6& S,
                       const Mat6& L) {
  // For any gain K, with S = L L^T,
  //   -K (P H^T)^T - (P H^T) K^T + K S K^T = E E^T - F F^T,
  //   F = (P H^T) L^-T,  E = (P H^T - K S) L^-T.
  // F F^T is the information the detection brings; E E^T >= 0 is what an imperfect K costs, and
  // it is second order in the error of K: the Joseph form's robustness. Both terms go into one
  // product of inner dimension 12 on the upper triangle (6 when E vanishes), which is then
  // mirrored: one pass over P.
  const int n = static_cast<int>(PHt.rows());
  const auto L_lower = L.triangularView<Eigen::Lower>();
  const Eigen::MatrixXd E = L_lower.solve((PHt - K * S).transpose()).transpose();
  const Eigen::MatrixXd F = L_lower.solve(PHt.transpose()).transpose();
  auto P = state_.MutableCovariance();
  // With the gain of Update, K S = P H^T up to rounding, so E is rounding: when |E| <= 1e-8 |F|,
  // E E^T is below 1e-16 of F F^T, under the last bit of P's entries, and adding it would
  // change nothing but the time (half the flops of the pass).
  if (E.squaredNorm() <= 1e-16 * F.squaredNorm()) {
    P.selfadjointView<Eigen::Upper>().rankUpdate(F, -1.0);
  } else {
    Eigen::MatrixXd A(n, 2 * kCameraDim);
    A.leftCols<kCameraDim>() = E;
    A.rightCols<kCameraDim>() = F;
    Eigen::MatrixXd B = A;
    B.rightCols<kCameraDim>() *= -1.0;
    P.triangularView<Eigen::Upper>() += A * B.transpose();
  }
  MirrorUpperToLower(P);
}

void Ekf::ApplyCorrection(const Eigen::VectorXd& dx) {
  Pose2& robot = state_.robot_;
  robot.x += dx[0];
  robot.y += dx[1];
  robot.theta = WrapAngle(robot.theta + dx[2]);

  for (EkfRobotClone& clone : state_.clones_) {
    clone.pose.x += dx[clone.offset];
    clone.pose.y += dx[clone.offset + 1];
    clone.pose.theta = WrapAngle(clone.pose.theta + dx[clone.offset + 2]);
  }

  auto P = state_.MutableCovariance();
  for (EkfCamera& camera : state_.cameras_) {
    Vec6& c = camera.xyz_rpy;
    c += dx.segment<kCameraDim>(camera.offset);
    // Past +-90 deg, (roll, pitch, yaw) and (roll + pi, +-pi - pitch, yaw + pi) are the same
    // rotation; switching to the second keeps pitch in range, and since d(+-pi - pitch) =
    // -d pitch the pitch row and column of P change sign.
    if (std::abs(c[4]) > 0.5 * std::numbers::pi) {
      c[4] = std::copysign(std::numbers::pi, c[4]) - c[4];
      c[3] += std::numbers::pi;
      c[5] += std::numbers::pi;
      // The first estimate is a linearization point in the same chart: move it with the
      // same map so H stays the Jacobian in the state's (new) coordinates.
      Vec6& first = camera.xyz_rpy_first_estimate;
      first[4] = std::copysign(std::numbers::pi, c[4]) - first[4];
      first[3] += std::numbers::pi;
      first[5] += std::numbers::pi;
      const int pitch = camera.offset + 4;
      P.row(pitch) *= -1.0;
      P.col(pitch) *= -1.0;
      if (probe_) probe_->FlipPitch(camera.cam);
    }
    c[3] = WrapAngle(c[3]);
    c[5] = WrapAngle(c[5]);
  }
}

}  // namespace camnet
