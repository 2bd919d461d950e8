#include "camnet/explore/plan_prediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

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

// Places a new camera from the robot and one image: the state grows by its six rows.
void AddCamera(BeliefSnapshot* b, const NewCameraModel& model) {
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
      J.measurement * (model.noise.per_image + model.noise.shared) * J.measurement.transpose();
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
                           const PredictionOptions& options, const NewCameraModel* new_camera) {
  options.Validate();
  const OdometryModel odometry(options.odometry);
  BeliefSnapshot b = before;
  for (const PlanLeg& leg : legs) {
    DriveLeg(&b, leg, options, odometry);
    if (leg.camera >= 0) {
      const int i = b.IndexOf(leg.camera);
      if (i < 0) {
        throw std::invalid_argument("PredictPlan: camera " + std::to_string(leg.camera) +
                                    " is not in the snapshot");
      }
      ApplyVisit(&b, i, leg.noise, options.images_per_visit);
    }
    if (leg.new_camera) {
      if (new_camera == nullptr) {
        throw std::invalid_argument("PredictPlan: a leg finds a new camera but no model is given");
      }
      AddCamera(&b, *new_camera);
      const int turns = 4;  // the manoeuvre's turning, in four steps
      for (int k = 0; k < turns && options.manoeuvre_turn_rad > 0.0; ++k) {
        Propagate(&b, IncrementFromTurnAndDistance(options.manoeuvre_turn_rad / turns, 0.0),
                  odometry);
      }
      ApplyVisit(&b, b.NumCameras() - 1, new_camera->noise, options.manoeuvre_images);
    }
  }
  return b;
}

}  // namespace camnet
