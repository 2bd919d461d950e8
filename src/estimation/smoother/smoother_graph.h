#pragma once
// The smoother's record of a run: the variables (robot pose nodes, cameras with their
// intrinsics) and the measurements between them (odometry between consecutive nodes, camera
// observations at a node). The Ceres problem is built from it (smoother_problem.h), kept
// between solves and extended by what was recorded since, and works in place on the blocks
// stored here: nodes and cameras live in deques, whose elements never move when new ones are
// appended, so the problem's pointers into them stay valid.

#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/core/relative_pose_measurement.h"
#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet::smoother_internal {

// One robot pose variable, with the odometry that led to it from the previous node.
struct RobotNode {
  std::int64_t t_ns = 0;
  Pose2Block pose = {0.0, 0.0, 0.0};  // T_world_robot (x, y, theta), Ceres works on it in place
  Pose2 increment;                    // the previous node's pose -> this one (unused for node 0)
  Mat3 increment_covariance = Mat3::Zero();
  double distance_m = 0.0;  // |d| travelled since the previous node (for interpolation)
  double turn_rad = 0.0;    // |dtheta| turned since the previous node
  bool solved = false;      // has been through a solve (not re-initialized afterwards)
};

// One target corner seen in one image.
struct CornerMeasurement {
  Vec3 p_robot = Vec3::Zero();  // the corner in the robot frame (target model)
  Vec2 uv = Vec2::Zero();       // detected pixel, OpenCV convention
};

struct CameraRecord {
  int cam = -1;
  Pose3Block pose = {0, 0, 0, 0, 0, 0, 1};  // T_world_cam [t, q]
  CameraModel model;                        // intrinsics block = model.params (refined in place)
  bool has_model = false;
  IntrinsicsVector prior_mean = IntrinsicsVector::Zero();  // the model given to AddCamera
  bool solved = false;
  // Index (into SmootherGraph::cameras) of the camera whose intrinsics block this one's corners
  // use (NetworkSmoother::SetSameLens: one physical camera under several identities), or -1
  // for its own.
  int lens = -1;
};

struct ObservationRecord {
  int camera = -1;  // index into SmootherGraph::cameras
  int node = -1;    // index into SmootherGraph::nodes
  RelativePoseMeasurement z;
  Mat6 sqrt_information = Mat6::Identity();  // U of z.covariance
  std::vector<CornerMeasurement> corners;    // empty when only the pose was given
};

// One Propagate call (and the start): where its pose sits relative to the nodes.
struct StepRecord {
  std::int64_t t_ns = 0;
  int node = 0;             // the latest node at or before this step
  Pose2 offset;             // composed odometry from that node to this step
  double distance_m = 0.0;  // travelled from that node
  double turn_rad = 0.0;    // turned from that node
};

struct SmootherGraph {
  std::deque<RobotNode> nodes;
  std::deque<CameraRecord> cameras;
  std::unordered_map<int, int> camera_index;  // camera id -> index into cameras
  std::vector<ObservationRecord> observations;
  std::vector<StepRecord> steps;
  // Intrinsics priors, by camera id (may arrive before the camera).
  std::unordered_map<int, IntrinsicsCovariance> intrinsics_priors;
  // Camera id -> the id whose lens it shares (SetSameLens; may arrive before the camera).
  std::unordered_map<int, int> same_lens;

  // Gauge: the first node's prior (constant when the covariance is zero).
  Pose2 prior_mean;
  Mat3 prior_covariance = Mat3::Zero();
  bool gauge_constant = true;

  // Odometry since the latest node, composed, with its covariance.
  Pose2 pending;
  Mat3 pending_covariance = Mat3::Zero();
  double pending_distance_m = 0.0;
  double pending_turn_rad = 0.0;
  bool pending_motion = false;

  // The intrinsics block a camera's corners use (its own, or its lens owner's).
  double* IntrinsicsBlock(int c) {
    const int owner = cameras[c].lens >= 0 ? cameras[c].lens : c;
    return cameras[owner].model.params.data();
  }
  // The camera record of a camera id, or nullptr.
  const CameraRecord* FindCamera(int cam) const {
    const auto it = camera_index.find(cam);
    return it == camera_index.end() ? nullptr : &cameras[it->second];
  }
};

}  // namespace camnet::smoother_internal
