#include "camnet/explore/plan_prediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "camnet/estimation/ekf/relative_pose_model.h"

namespace camnet {
namespace {

// The robot <- robot o increment step on the joint: the robot block and its cross terms.
void Propagate(BeliefSnapshot* b, const Pose2& increment, const OdometryModel& odometry) {
  const Mat3 F = ComposeJacobianLeft(b->robot, increment);
  const Mat3 G = ComposeJacobianRight(b->robot, increment);
  const Mat3 Q = odometry.IncrementCovariance(increment);
  Eigen::MatrixXd& P = b->covariance;
  const int m = static_cast<int>(P.cols()) - 3;
  if (m > 0) {
    const Eigen::MatrixXd cross = F * P.topRightCorner(3, m);
    P.topRightCorner(3, m) = cross;
    P.bottomLeftCorner(m, 3) = cross.transpose();
  }
  P.topLeftCorner<3, 3>() = F * P.topLeftCorner<3, 3>() * F.transpose() + G * Q * G.transpose();
  b->robot = Compose(b->robot, increment);
}

void DriveLeg(BeliefSnapshot* b, const PlanLeg& leg, const PredictionOptions& options,
              const OdometryModel& odometry) {
  if (leg.turn_rad != 0.0) Propagate(b, IncrementFromTurnAndDistance(leg.turn_rad, 0.0), odometry);
  const int steps = std::max(1, static_cast<int>(std::ceil(leg.length_m / options.step_m)));
  if (leg.length_m > 0.0) {
    const Pose2 step = IncrementFromTurnAndDistance(0.0, leg.length_m / steps);
    for (int k = 0; k < steps; ++k) Propagate(b, step, odometry);
  }
  if (leg.end_pose) b->robot = *leg.end_pose;
}

// The part of B that fits inside P (B' <= 0.999 P in the Loewner order), so that P - B' stays
// positive: the belief's own bias may have been taken at another geometry.
Mat6 FitInside(const Mat6& P, const Mat6& B) {
  const Eigen::SelfAdjointEigenSolver<Mat6> p(P);
  const Vec6 d = p.eigenvalues().cwiseMax(1e-18);
  const Mat6 S = p.eigenvectors() * d.cwiseSqrt().asDiagonal() * p.eigenvectors().transpose();
  const Mat6 Si =
      p.eigenvectors() * d.cwiseSqrt().cwiseInverse().asDiagonal() * p.eigenvectors().transpose();
  const Eigen::SelfAdjointEigenSolver<Mat6> m(Si * B * Si);
  const Vec6 clipped = m.eigenvalues().cwiseMax(0.0).cwiseMin(0.999);
  return S * m.eigenvectors() * clipped.asDiagonal() * m.eigenvectors().transpose() * S;
}

// Scales the held-out blocks (one per camera, at the cameras' rows) by the one factor in
// (0, 1] that keeps the joint P - blockdiag(held) positive. FitInside keeps each camera's own
// block positive, but the robot's and the other cameras' covariances with a camera carry its
// bias too, so taking it out of the diagonal block alone can leave the joint indefinite (with
// little odometry noise, where the biases are most of the map's covariance). The factor is
// 0.999 / the largest eigenvalue of L^-1 D L^-T (P = L L^T, D = blockdiag(held)); held stays as
// it is when the joint is positive without it.
void KeepJointPositive(const Eigen::MatrixXd& P, std::vector<Mat6>* held) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(P.rows(), P.cols());
  for (int i = 0; i < static_cast<int>(held->size()); ++i) {
    const int r = BeliefSnapshot::Row(i);
    D.block<6, 6>(r, r) = (*held)[i];
  }
  if (Eigen::LLT<Eigen::MatrixXd>(P - D).info() == Eigen::Success) return;
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  double alpha = 0.0;
  if (llt.info() == Eigen::Success) {
    const Eigen::MatrixXd half = llt.matrixL().solve(D);              // L^-1 D
    const Eigen::MatrixXd M = llt.matrixL().solve(half.transpose());  // L^-1 D L^-T
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()),
                                                                          Eigen::EigenvaluesOnly)
                               .eigenvalues()
                               .maxCoeff();
    alpha = largest > 0.0 ? std::min(1.0, 0.999 / largest) : 1.0;
  }
  for (Mat6& h : *held) h *= alpha;
}

// Places a new camera from the robot and one image: the state grows by its six rows.
void AddCamera(BeliefSnapshot* b, const NewCameraModel& model, bool irreducible) {
  const PlacementJacobians J = PlaceCameraJacobians(b->robot, model.T_cam_robot);
  Eigen::MatrixXd& P = b->covariance;
  const int n = static_cast<int>(P.rows());
  Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(n + 6, n + 6);
  grown.topLeftCorner(n, n) = P;
  const Eigen::MatrixXd cross = J.robot * P.topRows(3);  // 6 x n
  grown.block(n, 0, 6, n) = cross;
  grown.block(0, n, n, 6) = cross.transpose();
  grown.block<6, 6>(n, n) =
      J.robot * P.topLeftCorner<3, 3>() * J.robot.transpose() +
      J.measurement * (model.noise.per_image + (irreducible ? Mat6::Zero() : model.noise.shared)) *
          J.measurement.transpose();
  P = std::move(grown);
  b->cams.push_back(-1 - static_cast<int>(std::count_if(b->cams.begin(), b->cams.end(),
                                                        [](int c) { return c < 0; })));
  b->T_world_cam.push_back(PlaceCamera(b->robot, model.T_cam_robot));
}

}  // namespace

void PredictionOptions::Validate() const {
  odometry.Validate();
  if (!(step_m > 0.0) || !std::isfinite(step_m)) {
    throw std::invalid_argument("PredictionOptions: step_m must be > 0");
  }
  if (images_per_visit < 1) throw std::invalid_argument("PredictionOptions: images_per_visit < 1");
  if (manoeuvre_images < 1) throw std::invalid_argument("PredictionOptions: manoeuvre_images < 1");
  if (!(manoeuvre_turn_rad >= 0.0) || !std::isfinite(manoeuvre_turn_rad)) {
    throw std::invalid_argument("PredictionOptions: manoeuvre_turn_rad must be >= 0");
  }
}

Mat6 CameraBiasCovariance(const Pose3& T_world_cam, const Pose3& T_cam_robot, const Mat6& shared) {
  const Mat6 N = MeasurementTangentToCameraFrameError(T_cam_robot);
  const Mat6 J = CameraFrameErrorToWorldTangent(T_world_cam);
  const Mat6 B = J * N * shared * N.transpose() * J.transpose();
  return 0.5 * (B + B.transpose());
}

namespace {

void Visit(BeliefSnapshot* b, int i, const VisitNoise& noise, int images, bool irreducible) {
  VisitNoise used = noise;
  if (irreducible) used.shared.setZero();
  ApplyVisit(b, i, used, images);
}

}  // namespace

void ApplyVisit(BeliefSnapshot* b, int i, const VisitNoise& noise, int images) {
  if (i < 0 || i >= b->NumCameras()) {
    throw std::invalid_argument("ApplyVisit: camera index " + std::to_string(i) + " of " +
                                std::to_string(b->NumCameras()));
  }
  const VisitJacobians J = VisitMeasurementJacobians(b->robot, b->T_world_cam[i]);
  Eigen::MatrixXd& P = b->covariance;
  const int r = BeliefSnapshot::Row(i);
  // P H^T with H = [J.robot, 0, ..., J.camera, ...]: only two column blocks of H are non-zero.
  const Eigen::MatrixXd PHt =
      P.leftCols(3) * J.robot.transpose() + P.middleCols(r, 6) * J.camera.transpose();
  Mat6 S = J.robot * PHt.topRows(3) + J.camera * PHt.middleRows(r, 6);
  S += noise.per_image / images + noise.shared;
  S = (0.5 * (S + S.transpose())).eval();
  const Eigen::LLT<Mat6> llt(S);
  if (llt.info() != Eigen::Success) throw std::runtime_error("ApplyVisit: S is not positive");
  // P - PHt S^-1 PHt^T, kept symmetric.
  const Eigen::MatrixXd W = llt.matrixL().solve(PHt.transpose());  // L^-1 H P
  P.noalias() -= W.transpose() * W;
  P = (0.5 * (P + P.transpose())).eval();
}

BeliefSnapshot PredictPlan(const BeliefSnapshot& before, const std::vector<PlanLeg>& legs,
                           const PredictionOptions& options, const NewCameraModel* new_camera,
                           const std::vector<Mat6>& camera_bias) {
  options.Validate();
  const bool irreducible = options.shared_error_irreducible;
  if (irreducible && !camera_bias.empty() &&
      static_cast<int>(camera_bias.size()) != before.NumCameras()) {
    throw std::invalid_argument("PredictPlan: " + std::to_string(camera_bias.size()) +
                                " camera biases for " + std::to_string(before.NumCameras()) +
                                " cameras");
  }
  const OdometryModel odometry(options.odometry);
  BeliefSnapshot b = before;
  // The irreducible parts, held out while the legs update the rest.
  std::vector<Mat6> held;
  if (irreducible) {
    for (int i = 0; i < before.NumCameras(); ++i) {
      const int r = BeliefSnapshot::Row(i);
      held.push_back(camera_bias.empty()
                         ? Mat6::Zero()
                         : FitInside(b.covariance.block<6, 6>(r, r), camera_bias[i]));
    }
    KeepJointPositive(b.covariance, &held);
    for (int i = 0; i < static_cast<int>(held.size()); ++i) {
      const int r = BeliefSnapshot::Row(i);
      b.covariance.block<6, 6>(r, r) -= held[i];
    }
  }
  for (const PlanLeg& leg : legs) {
    DriveLeg(&b, leg, options, odometry);
    if (leg.camera >= 0) {
      const int i = b.IndexOf(leg.camera);
      if (i < 0) {
        throw std::invalid_argument("PredictPlan: camera " + std::to_string(leg.camera) +
                                    " is not in the snapshot");
      }
      Visit(&b, i, leg.noise, options.images_per_visit, irreducible);
    }
    if (leg.new_camera) {
      if (new_camera == nullptr) {
        throw std::invalid_argument("PredictPlan: a leg finds a new camera but no model is given");
      }
      AddCamera(&b, *new_camera, irreducible);
      if (irreducible) {
        held.push_back(CameraBiasCovariance(b.T_world_cam.back(), new_camera->T_cam_robot,
                                            new_camera->noise.shared));
      }
      const int turns = 4;  // the manoeuvre's turning, in four steps
      for (int k = 0; k < turns && options.manoeuvre_turn_rad > 0.0; ++k) {
        Propagate(&b, IncrementFromTurnAndDistance(options.manoeuvre_turn_rad / turns, 0.0),
                  odometry);
      }
      Visit(&b, b.NumCameras() - 1, new_camera->noise, options.manoeuvre_images, irreducible);
    }
  }
  for (int i = 0; i < static_cast<int>(held.size()); ++i) {
    const int r = BeliefSnapshot::Row(i);
    b.covariance.block<6, 6>(r, r) += held[i];
  }
  return b;
}

}  // namespace camnet
