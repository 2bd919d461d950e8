// The `smoother:` section of a mapping config (camnet/pipeline/pipeline_config.h).

#include <map>
#include <stdexcept>
#include <string>

#include "camnet/pipeline/pipeline_config.h"

namespace camnet {
namespace {

template <typename Enum>
Enum ParseName(const ConfigNode& node, const std::map<std::string, Enum>& names) {
  const std::string name = node.As<std::string>();
  const auto it = names.find(name);
  if (it != names.end()) return it->second;
  std::string known;
  for (const auto& [n, value] : names) known += (known.empty() ? "" : ", ") + n;
  node.Fail("must be one of " + known + "; got '" + name + "'");
}

}  // namespace

const std::map<std::string, SmootherMeasurements>& SmootherMeasurementNames() {
  static const std::map<std::string, SmootherMeasurements> kNames = {
      {"corners", SmootherMeasurements::kCorners}, {"poses", SmootherMeasurements::kRelativePoses}};
  return kNames;
}
const std::map<std::string, SmootherRobotPoses>& SmootherRobotPoseNames() {
  static const std::map<std::string, SmootherRobotPoses> kNames = {
      {"every_step", SmootherRobotPoses::kEveryStep},
      {"keyframes", SmootherRobotPoses::kKeyframes}};
  return kNames;
}
const std::map<std::string, SmootherIntrinsics>& SmootherIntrinsicsNames() {
  static const std::map<std::string, SmootherIntrinsics> kNames = {
      {"fixed", SmootherIntrinsics::kFixed},
      {"free", SmootherIntrinsics::kFree},
      {"prior", SmootherIntrinsics::kFreeWithPrior}};
  return kNames;
}
const std::map<std::string, SmootherInitialization>& SmootherInitializationNames() {
  static const std::map<std::string, SmootherInitialization> kNames = {
      {"odometry", SmootherInitialization::kOdometry},
      {"relocalized", SmootherInitialization::kOdometryRelocalized},
      {"ekf", SmootherInitialization::kFilter}};
  return kNames;
}
const std::map<std::string, SmootherLinearSolver>& SmootherSolverNames() {
  static const std::map<std::string, SmootherLinearSolver> kNames = {
      {"sparse_normal_cholesky", SmootherLinearSolver::kSparseNormalCholesky},
      {"sparse_schur", SmootherLinearSolver::kSparseSchur},
      {"eigen_sparse", SmootherLinearSolver::kEigenSparseNormalCholesky}};
  return kNames;
}

SmoothingOptions ParseSmootherSection(const ConfigNode& node, SmoothingOptions o) {
  static const std::map<std::string, SmootherLoss> kLosses = {{"none", SmootherLoss::kNone},
                                                              {"huber", SmootherLoss::kHuber},
                                                              {"cauchy", SmootherLoss::kCauchy}};
  node.ExpectMap();
  node.ExpectKeys({"use_calibration_images",
                   "alternative_starts",
                   "joint_camera_covariance",
                   "measurements",
                   "robot_poses",
                   "keyframe_distance_m",
                   "keyframe_angle_rad",
                   "intrinsics",
                   "initialization",
                   "linear_solver",
                   "corner_loss",
                   "corner_loss_scale_px",
                   "pose_graph_warm_start",
                   "chordal_start",
                   "max_iterations",
                   "num_threads",
                   "compute_covariance",
                   "move_test",
                   "move_pass_gap_s",
                   "move_false_alarm_rate",
                   "move_min_pass_measurements",
                   "move_all_likelihood_ratios"});
  SmootherOptions& s = o.smoother;
  o.use_calibration_images = node.Get<bool>("use_calibration_images", o.use_calibration_images);
  o.alternative_starts = node.Get<bool>("alternative_starts", o.alternative_starts);
  o.joint_camera_covariance = node.Get<bool>("joint_camera_covariance", o.joint_camera_covariance);
  SmootherMoveTestOptions& m = o.move_test;
  m.enabled = node.Get<bool>("move_test", m.enabled);
  m.pass_gap_s = node.Get<double>("move_pass_gap_s", m.pass_gap_s);
  m.false_alarm_rate = node.Get<double>("move_false_alarm_rate", m.false_alarm_rate);
  m.min_pass_measurements = node.Get<int>("move_min_pass_measurements", m.min_pass_measurements);
  m.all_likelihood_ratios = node.Get<bool>("move_all_likelihood_ratios", m.all_likelihood_ratios);
  if (const auto n = node.Optional("measurements"))
    s.measurements = ParseName(*n, SmootherMeasurementNames());
  if (const auto n = node.Optional("robot_poses"))
    s.robot_poses = ParseName(*n, SmootherRobotPoseNames());
  s.keyframe_distance_m = node.Get<double>("keyframe_distance_m", s.keyframe_distance_m);
  s.keyframe_angle_rad = node.Get<double>("keyframe_angle_rad", s.keyframe_angle_rad);
  if (const auto n = node.Optional("intrinsics"))
    s.intrinsics = ParseName(*n, SmootherIntrinsicsNames());
  if (const auto n = node.Optional("initialization")) {
    s.initialization = ParseName(*n, SmootherInitializationNames());
  }
  if (const auto n = node.Optional("linear_solver"))
    s.linear_solver = ParseName(*n, SmootherSolverNames());
  if (const auto n = node.Optional("corner_loss")) s.corner_loss = ParseName(*n, kLosses);
  s.corner_loss_scale_px = node.Get<double>("corner_loss_scale_px", s.corner_loss_scale_px);
  s.pose_graph_warm_start = node.Get<bool>("pose_graph_warm_start", s.pose_graph_warm_start);
  s.chordal_start = node.Get<bool>("chordal_start", s.chordal_start);
  s.max_iterations = node.Get<int>("max_iterations", s.max_iterations);
  s.num_threads = node.Get<int>("num_threads", s.num_threads);
  s.compute_covariance = node.Get<bool>("compute_covariance", s.compute_covariance);
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
  return o;
}

}  // namespace camnet
