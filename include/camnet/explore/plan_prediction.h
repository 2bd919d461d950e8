#pragma once
// The planner's forecast (docs/exploration.md, "Predicting a plan"): the belief after driving a
// candidate plan, computed on a snapshot of the belief (camnet/explore/belief_snapshot.h) and
// not by the back-end, so it is the same for the EKF and the smoother. Along each leg the robot
// block grows by the odometry model's increments (with the joint's cross terms carried by the
// compose Jacobians); where a mapped camera sees the robot, the images of the visit update the
// joint as one linear-Gaussian measurement of z = T_cam_robot (camnet/explore/visit_model.h);
// where a new camera is found, it is placed from the robot and its first image (the state
// grows by six) and the calibration manoeuvre's turning and images follow.

#include <optional>
#include <vector>

#include "camnet/explore/belief_snapshot.h"
#include "camnet/explore/visit_model.h"
#include "camnet/odometry/odometry_model.h"

namespace camnet {

struct PredictionOptions {
  OdometryNoise odometry;     // the robot's own odometry model
  double step_m = 1.0;        // > 0: propagation step along a leg (m)
  int images_per_visit = 10;  // >= 1: images of a mapped camera while the robot passes it
  int manoeuvre_images = 30;  // >= 1: images of a new camera during its manoeuvre
  double manoeuvre_turn_rad = 6.283185307179586;  // >= 0: the manoeuvre's turning (rad)
  // Treat each camera's shared image error (its intrinsics) as a constant error of its frame
  // that no image removes: that part of each camera's covariance (PlanLeg::bias, the belief's
  // `camera_bias`) is held out of the updates and added back at the end, and visits use the
  // per-image noise only. False: the shared part is noise of each visit (once per visit).
  bool shared_error_irreducible = false;
  void Validate() const;  // std::invalid_argument naming the field
};

// A new camera as the planner expects to find it: where it hangs relative to the robot when it
// first sees it, and the noise of its images there (from a mapped camera, as the network's
// cameras hang alike).
struct NewCameraModel {
  Pose3 T_cam_robot = Pose3::Identity();
  VisitNoise noise;
};

// One stretch of a plan: turn in place by turn_rad, drive length_m straight on.
struct PlanLeg {
  double turn_rad = 0.0;
  double length_m = 0.0;
  // The robot's nominal pose at the end when the place is known (a visited node): the mean is
  // set to it there (the robot drives to the place, so its estimate ends there), the
  // covariance is untouched. Else the end follows from the turn and the length.
  std::optional<Pose2> end_pose;
  // A mapped camera (its id in the snapshot) that sees the robot at the end, with the noise of
  // one of its images there; -1: none.
  int camera = -1;
  VisitNoise noise;
  // A camera not yet mapped is found at the end and calibrated (needs a NewCameraModel).
  bool new_camera = false;
};

// The snapshot after the legs. New cameras are appended to cams with ids -1, -2, ... and their
// blocks to the covariance. With options.shared_error_irreducible, `camera_bias` holds each
// snapshot camera's irreducible part (box-plus tangent, in the order of cams; empty: none).
BeliefSnapshot PredictPlan(const BeliefSnapshot& before, const std::vector<PlanLeg>& legs,
                           const PredictionOptions& options,
                           const NewCameraModel* new_camera = nullptr,
                           const std::vector<Mat6>& camera_bias = {});

// A camera's constant frame error from the shared part of its images' noise at T_cam_robot,
// in the box-plus tangent of T_world_cam (the rigid error of the camera frame that every one of
// its images sees).
Mat6 CameraBiasCovariance(const Pose3& T_world_cam, const Pose3& T_cam_robot, const Mat6& shared);

// The joint after `images` images of camera index i (in `belief`) seeing the robot, each with
// `noise`: one update with the per-image part averaged and the shared part once.
void ApplyVisit(BeliefSnapshot* belief, int i, const VisitNoise& noise, int images);

}  // namespace camnet
