// Recording the run: construction, odometry (nodes and keyframes), camera placement and
// observations. Solving lives in network_smoother_solve.cpp, the read-out in
// network_smoother_readout.cpp.

#include "camnet/estimation/smoother/network_smoother.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "camnet/core/image_observation.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/pose3.h"
#include "estimation/smoother/smoother_impl.h"

namespace camnet {

using smoother_internal::CameraRecord;
using smoother_internal::CornerMeasurement;
using smoother_internal::ObservationRecord;
using smoother_internal::RobotNode;
using smoother_internal::StepRecord;

namespace {

// Symmetric (to a relative 1e-9), finite and positive semi-definite.
template <int N>
void CheckCovariance(const Eigen::Matrix<double, N, N>& C, const std::string& what) {
  if (!C.allFinite()) throw std::invalid_argument(what + " has non-finite entries");
  const double scale = C.cwiseAbs().maxCoeff();
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw std::invalid_argument(what + " is not symmetric");
  }
  const Eigen::Matrix<double, N, N> symmetric = 0.5 * (C + C.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(symmetric,
                                                                       Eigen::EigenvaluesOnly);
  if (eig.eigenvalues()(0) < -1e-9 * scale) {
    throw std::invalid_argument(what + " is not positive semi-definite");
  }
}

const SmootherOptions& Validated(const SmootherOptions& options) {
  options.Validate();
  return options;
}

}  // namespace

NetworkSmoother::NetworkSmoother(const Pose2& T_world_robot, const Mat3& robot_covariance,
                                 std::int64_t t_ns, const TargetModel* target,
                                 const SmootherOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = Validated(options);
  if (s.options.measurements == SmootherMeasurements::kCorners && target == nullptr) {
    throw std::invalid_argument("NetworkSmoother: corner mode needs the target model");
  }
  if (target != nullptr) s.target = *target;
  if (!std::isfinite(T_world_robot.x) || !std::isfinite(T_world_robot.y) ||
      !std::isfinite(T_world_robot.theta)) {
    throw std::invalid_argument("NetworkSmoother: initial pose is not finite");
  }
  CheckCovariance<3>(robot_covariance, "NetworkSmoother: initial robot covariance");
  s.graph.prior_mean = T_world_robot;
  s.graph.prior_covariance = 0.5 * (robot_covariance + robot_covariance.transpose());
  s.graph.gauge_constant = robot_covariance.isZero(0.0);
  if (!s.graph.gauge_constant) {
    // Fails early (with the reason) if the prior cannot whiten.
    SqrtInformationFromCovariance<3>(s.graph.prior_covariance);
  }
  RobotNode first;
  first.t_ns = t_ns;
  first.pose = ToBlock(Pose2{T_world_robot.x, T_world_robot.y, WrapAngle(T_world_robot.theta)});
  s.graph.nodes.push_back(first);
  s.graph.steps.push_back(StepRecord{t_ns, 0, Pose2{}, 0.0, 0.0});
  s.t_ns = t_ns;
  s.robot_covariance = s.graph.prior_covariance;
  if (s.options.initialization == SmootherInitialization::kFilter) {
    s.filter = std::make_unique<Ekf>(T_world_robot, s.graph.prior_covariance, t_ns);
  }
}

NetworkSmoother::~NetworkSmoother() = default;

Pose2 NetworkSmoother::Impl::CurrentPose() const {
  return Compose(Pose2FromBlock(graph.nodes.back().pose.data()), graph.pending);
}

void NetworkSmoother::Impl::CreateNode() {
  RobotNode node;
  node.t_ns = t_ns;
  Pose2 initial = CurrentPose();
  if (filter) initial = filter->RobotPose();
  node.pose = ToBlock(initial);
  node.increment = graph.pending;
  node.increment_covariance = graph.pending_covariance;
  node.distance_m = graph.pending_distance_m;
  node.turn_rad = graph.pending_turn_rad;
  graph.nodes.push_back(node);
  ++generation;
  graph.pending = Pose2{};
  graph.pending_covariance.setZero();
  graph.pending_distance_m = 0.0;
  graph.pending_turn_rad = 0.0;
  graph.pending_motion = false;
  // The latest step is at the current time: it now sits exactly on the new node.
  graph.steps.back() =
      StepRecord{t_ns, static_cast<int>(graph.nodes.size()) - 1, Pose2{}, 0.0, 0.0};
}

int NetworkSmoother::Impl::NodeAtCurrentTime() {
  if (graph.pending_motion) CreateNode();
  return static_cast<int>(graph.nodes.size()) - 1;
}

void NetworkSmoother::Propagate(std::int64_t t_ns, const Pose2& increment,
                                const Mat3& increment_covariance) {
  Impl& s = *impl_;
  if (t_ns < s.t_ns) {
    throw std::invalid_argument("NetworkSmoother::Propagate: time goes backwards (" +
                                std::to_string(t_ns) + " ns < " + std::to_string(s.t_ns) + " ns)");
  }
  if (!std::isfinite(increment.x) || !std::isfinite(increment.y) ||
      !std::isfinite(increment.theta)) {
    throw std::invalid_argument("NetworkSmoother::Propagate: increment is not finite");
  }
  CheckCovariance<3>(increment_covariance, "NetworkSmoother::Propagate: increment covariance");
  const Mat3 Q = 0.5 * (increment_covariance + increment_covariance.transpose());

  // Carry the reported covariances forward as the EKF would (cameras are static).
  const Pose2 current = s.CurrentPose();
  const Mat3 F = ComposeJacobianLeft(current, increment);
  const Mat3 G = ComposeJacobianRight(current, increment);
  s.robot_covariance = F * s.robot_covariance * F.transpose() + G * Q * G.transpose();
  s.robot_covariance = 0.5 * (s.robot_covariance + s.robot_covariance.transpose()).eval();
  for (auto& P_rc : s.robot_camera_covariance) P_rc = (F * P_rc).eval();
  s.WithFilter([&](Ekf& ekf) { ekf.Propagate(t_ns, increment, Q); });

  // A zero step with zero covariance: the robot stood still, so the pose is the same variable.
  const bool moved =
      !(increment.x == 0.0 && increment.y == 0.0 && increment.theta == 0.0 && Q.isZero(0.0));
  if (moved) {
    auto& g = s.graph;
    const Mat3 J_pending = ComposeJacobianLeft(g.pending, increment);
    const Mat3 J_step = ComposeJacobianRight(g.pending, increment);
    g.pending_covariance =
        J_pending * g.pending_covariance * J_pending.transpose() + J_step * Q * J_step.transpose();
    g.pending_covariance = 0.5 * (g.pending_covariance + g.pending_covariance.transpose()).eval();
    g.pending = Compose(g.pending, increment);
    g.pending_distance_m += std::hypot(increment.x, increment.y);
    g.pending_turn_rad += std::abs(increment.theta);
    g.pending_motion = true;
  }
  s.t_ns = t_ns;
  s.graph.steps.push_back(StepRecord{t_ns, static_cast<int>(s.graph.nodes.size()) - 1,
                                     s.graph.pending, s.graph.pending_distance_m,
                                     s.graph.pending_turn_rad});
  if (!moved) return;
  const bool keyframe = s.options.robot_poses == SmootherRobotPoses::kEveryStep ||
                        s.graph.pending_distance_m >= s.options.keyframe_distance_m ||
                        s.graph.pending_turn_rad >= s.options.keyframe_angle_rad;
  if (keyframe) s.CreateNode();
}

int NetworkSmoother::Impl::CameraIndex(int cam, const char* where) const {
  const auto it = graph.camera_index.find(cam);
  if (it == graph.camera_index.end()) {
    throw std::invalid_argument(std::string(where) + ": camera " + std::to_string(cam) +
                                " is not mapped");
  }
  return it->second;
}

Mat6 NetworkSmoother::Impl::CheckObservation(const Observation& observation,
                                             const char* where) const {
  const RelativePoseMeasurement& z = observation.measurement;
  // A detection belongs to the pose of the latest odometry record at or before its time (the
  // pipeline's rule); one from before that record has lost its pose.
  if (z.t_ns < t_ns) {
    throw std::invalid_argument(std::string(where) + ": detection of camera " +
                                std::to_string(z.cam) + " at " + std::to_string(z.t_ns) +
                                " ns is older than the latest odometry (" + std::to_string(t_ns) +
                                " ns)");
  }
  if (!z.T_cam_robot.matrix().allFinite()) {
    throw std::invalid_argument(std::string(where) + ": T_cam_robot of camera " +
                                std::to_string(z.cam) + " is not finite");
  }
  if (observation.image != nullptr && observation.image->cam != z.cam) {
    throw std::invalid_argument(std::string(where) + ": the image is from camera " +
                                std::to_string(observation.image->cam) +
                                ", the measurement from camera " + std::to_string(z.cam));
  }
  try {
    return SqrtInformationFromCovariance<6>(z.covariance);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(where) + ": camera " + std::to_string(z.cam) +
                                "'s measurement " + e.what());
  }
}

std::vector<CornerMeasurement> NetworkSmoother::Impl::Corners(const Observation& observation,
                                                              const char* where) const {
  std::vector<CornerMeasurement> corners;
  if (observation.image == nullptr || !target) return corners;
  std::unordered_map<int, int> seen;
  for (const TagObservation& tag : observation.image->tags) ++seen[tag.tag_id];
  for (const TagObservation& tag : observation.image->tags) {
    // A tag id seen twice in one image is ambiguous: neither copy can be trusted.
    if (seen[tag.tag_id] != 1 || target->FindTag(tag.tag_id) == nullptr) continue;
    const auto p_robot = target->CornersInRobot(tag.tag_id);
    for (int c = 0; c < 4; ++c) {
      if (!tag.corners[c].allFinite()) {
        throw std::invalid_argument(std::string(where) + ": tag " + std::to_string(tag.tag_id) +
                                    " has a non-finite corner");
      }
      corners.push_back(CornerMeasurement{p_robot[c], tag.corners[c]});
    }
  }
  return corners;
}

void NetworkSmoother::Impl::RecordObservation(int camera, int node, const Observation& observation,
                                              const Mat6& sqrt_information, const char* where) {
  ObservationRecord record;
  record.camera = camera;
  record.node = node;
  record.z = observation.measurement;
  record.sqrt_information = sqrt_information;
  if (options.measurements == SmootherMeasurements::kCorners) {
    record.corners = Corners(observation, where);
  }
  graph.observations.push_back(std::move(record));
  ++generation;
}

void NetworkSmoother::AddCamera(const Observation& observation, const CameraModel* intrinsics) {
  static constexpr char kWhere[] = "NetworkSmoother::AddCamera";
  Impl& s = *impl_;
  const RelativePoseMeasurement& z = observation.measurement;
  if (s.graph.camera_index.count(z.cam) != 0) {
    throw std::invalid_argument(std::string(kWhere) + ": camera " + std::to_string(z.cam) +
                                " is already mapped");
  }
  const Mat6 U = s.CheckObservation(observation, kWhere);
  if (s.options.measurements == SmootherMeasurements::kCorners) {
    if (intrinsics == nullptr) {
      throw std::invalid_argument(std::string(kWhere) + ": camera " + std::to_string(z.cam) +
                                  " needs intrinsics in corner mode");
    }
    intrinsics->Validate();
  }
  int lens = -1;
  if (const auto it = s.graph.same_lens.find(z.cam); it != s.graph.same_lens.end()) {
    const auto owner = s.graph.camera_index.find(it->second);
    if (owner == s.graph.camera_index.end()) {
      throw std::invalid_argument(std::string(kWhere) + ": camera " + std::to_string(z.cam) +
                                  " shares the lens of camera " + std::to_string(it->second) +
                                  ", which is not mapped");
    }
    lens = s.graph.cameras[owner->second].lens >= 0 ? s.graph.cameras[owner->second].lens
                                                    : owner->second;
  }
  const int node = s.NodeAtCurrentTime();
  const Pose2 robot = Pose2FromBlock(s.graph.nodes[node].pose.data());
  const Pose3 T_robot_cam = Inverse(z.T_cam_robot);
  Pose3 T_world_cam = Compose(Lift(robot), T_robot_cam);
  s.WithFilter([&](Ekf& ekf) {
    ekf.AddCamera(observation, intrinsics);
    T_world_cam = ekf.CameraPose(z.cam);
  });

  CameraRecord camera;
  camera.cam = z.cam;
  camera.pose = ToBlock(T_world_cam);
  if (intrinsics != nullptr) {
    camera.model = *intrinsics;
    camera.has_model = true;
    camera.prior_mean = intrinsics->params;
  }
  camera.lens = lens;
  if (lens >= 0) camera.model = s.graph.cameras[lens].model;
  const int index = static_cast<int>(s.graph.cameras.size());
  s.graph.cameras.push_back(camera);
  s.graph.camera_index[z.cam] = index;
  s.RecordObservation(index, node, observation, U, kWhere);

  // Placement covariance, as the EKF's augmentation: T_world_cam = Lift(r) * (z ⊞ ν)⁻¹.
  const Mat6 J_lift = ComposeJacobianLeft(Lift(robot), T_robot_cam);
  const Eigen::Matrix<double, 6, 3> G_r = J_lift * LiftJacobian(robot);
  const Mat6 G_z = ComposeJacobianRight(Lift(robot), T_robot_cam) * InverseJacobian(z.T_cam_robot);
  const Mat3& P_rr = s.robot_covariance;
  Mat6 P_cc = G_r * P_rr * G_r.transpose() + G_z * z.covariance * G_z.transpose();
  s.camera_covariance.push_back(0.5 * (P_cc + P_cc.transpose()));
  s.robot_camera_covariance.push_back(P_rr * G_r.transpose());
  const auto prior = s.graph.intrinsics_priors.find(z.cam);
  s.intrinsics_covariance.push_back(
      prior != s.graph.intrinsics_priors.end() ? prior->second : IntrinsicsCovariance::Zero());
  if (s.options.incremental) Solve();
}

ObservationResult NetworkSmoother::Observe(const Observation& observation) {
  static constexpr char kWhere[] = "NetworkSmoother::Observe";
  Impl& s = *impl_;
  const RelativePoseMeasurement& z = observation.measurement;
  const int camera = s.CameraIndex(z.cam, kWhere);
  const Mat6 U = s.CheckObservation(observation, kWhere);
  const int node = s.NodeAtCurrentTime();
  RobotNode& robot = s.graph.nodes[node];
  if (s.options.initialization == SmootherInitialization::kOdometryRelocalized && !robot.solved) {
    // Where this camera's measurement puts the robot; later steps dead-reckon from here.
    const Pose3 T_world_cam = Pose3FromBlock(s.graph.cameras[camera].pose.data());
    robot.pose = ToBlock(ProjectToPose2(Compose(T_world_cam, z.T_cam_robot)));
  }
  s.WithFilter([&](Ekf& ekf) {
    ekf.Observe(observation);
    if (!robot.solved) robot.pose = ToBlock(ekf.RobotPose());
  });
  s.RecordObservation(camera, node, observation, U, kWhere);
  ObservationResult result;
  result.cam = z.cam;
  result.t_ns = z.t_ns;
  result.accepted = true;
  return result;
}

void NetworkSmoother::SetIntrinsicsPrior(int cam, const IntrinsicsCovariance& covariance) {
  CheckCovariance<kNumIntrinsics>(covariance, "NetworkSmoother::SetIntrinsicsPrior: camera " +
                                                  std::to_string(cam) + "'s covariance");
  Impl& s = *impl_;
  const IntrinsicsCovariance symmetric = 0.5 * (covariance + covariance.transpose());
  s.graph.intrinsics_priors[cam] = symmetric;
  const auto it = s.graph.camera_index.find(cam);
  if (it != s.graph.camera_index.end()) {
    // The camera's prior factor is already in the kept problem: build it anew.
    s.problem.reset();
    ++s.generation;
    if (!s.graph.cameras[it->second].solved) s.intrinsics_covariance[it->second] = symmetric;
  }
}

void NetworkSmoother::SetSameLens(int cam, int lens_cam) {
  Impl& s = *impl_;
  if (cam == lens_cam) {
    throw std::invalid_argument("NetworkSmoother::SetSameLens: camera " + std::to_string(cam) +
                                " cannot share its own lens");
  }
  if (s.graph.camera_index.count(cam) != 0) {
    throw std::invalid_argument("NetworkSmoother::SetSameLens: camera " + std::to_string(cam) +
                                " is already mapped (call it before the camera's AddCamera)");
  }
  s.graph.same_lens[cam] = lens_cam;
}

void NetworkSmoother::SetInitialEstimate(const std::vector<StampedPose2>& trajectory,
                                         const std::map<int, Pose3>& cameras,
                                         const std::map<int, CameraModel>& intrinsics) {
  static constexpr char kWhere[] = "NetworkSmoother::SetInitialEstimate";
  Impl& s = *impl_;
  ++s.generation;
  s.initial_estimate_given = true;
  for (const auto& [cam, T_world_cam] : cameras) {
    const int index = s.CameraIndex(cam, kWhere);
    if (!T_world_cam.matrix().allFinite()) {
      throw std::invalid_argument(std::string(kWhere) + ": camera " + std::to_string(cam) +
                                  "'s pose is not finite");
    }
    CameraRecord& camera = s.graph.cameras[index];
    if (!camera.solved) camera.pose = ToBlock(T_world_cam);
  }
  for (const auto& [cam, model] : intrinsics) {
    CameraRecord& camera = s.graph.cameras[s.CameraIndex(cam, kWhere)];
    model.Validate();
    if (!camera.solved && camera.has_model) camera.model.params = model.params;
  }
  if (trajectory.empty()) return;
  for (const StampedPose2& pose : trajectory) {
    if (!std::isfinite(pose.pose.x) || !std::isfinite(pose.pose.y) ||
        !std::isfinite(pose.pose.theta)) {
      throw std::invalid_argument(std::string(kWhere) + ": the trajectory pose at " +
                                  std::to_string(pose.t_ns) + " ns is not finite");
    }
  }
  // With a constant gauge the first pose is the world frame's definition: it stays.
  for (std::size_t n = s.graph.gauge_constant ? 1 : 0; n < s.graph.nodes.size(); ++n) {
    RobotNode& node = s.graph.nodes[n];
    if (node.solved) continue;
    const auto it =
        std::upper_bound(trajectory.begin(), trajectory.end(), node.t_ns,
                         [](std::int64_t t, const StampedPose2& pose) { return t < pose.t_ns; });
    if (it == trajectory.begin()) continue;
    const Pose2& pose = std::prev(it)->pose;
    node.pose = ToBlock(Pose2{pose.x, pose.y, WrapAngle(pose.theta)});
  }
}

}  // namespace camnet
