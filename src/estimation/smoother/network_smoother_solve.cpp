// Solving the recorded run and recovering its marginal covariances.

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/smoother/smoother_covariance.h"
#include "estimation/smoother/smoother_impl.h"
#include "estimation/smoother/smoother_problem.h"

namespace camnet {

using smoother_internal::ProblemKind;
using smoother_internal::SmootherMarginals;
using smoother_internal::SmootherProblem;

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ProblemKind MainKind(const SmootherOptions& options) {
  return options.measurements == SmootherMeasurements::kCorners ? ProblemKind::kCorners
                                                                : ProblemKind::kRelativePoses;
}

}  // namespace

SmootherSummary NetworkSmoother::Solve() {
  Impl& s = *impl_;
  // The latest pose becomes a variable, so that the robot covariance now is a marginal.
  s.NodeAtCurrentTime();
  SmootherSummary summary;
  const auto start = std::chrono::steady_clock::now();

  const bool new_camera = std::any_of(s.graph.cameras.begin(), s.graph.cameras.end(),
                                      [](const auto& camera) { return !camera.solved; });
  if (MainKind(s.options) == ProblemKind::kCorners && s.options.pose_graph_warm_start &&
      new_camera) {
    SmootherProblem warm(s.graph, s.options, ProblemKind::kRelativePoses);
    const ceres::Solver::Summary warm_summary = warm.Solve();
    summary.iterations += static_cast<int>(warm_summary.iterations.size());
  }
  SmootherProblem problem(s.graph, s.options, MainKind(s.options));
  const ceres::Solver::Summary solver_summary = problem.Solve();
  summary.solve_seconds = SecondsSince(start);
  if (solver_summary.termination_type == ceres::FAILURE &&
      solver_summary.num_successful_steps == 0 && solver_summary.iterations.empty()) {
    throw std::runtime_error("NetworkSmoother::Solve: Ceres rejected the problem: " +
                             solver_summary.message);
  }
  summary.usable = solver_summary.IsSolutionUsable();
  summary.message = solver_summary.message;
  summary.ceres_report = solver_summary.FullReport();
  summary.initialization_warning = s.filter_dropped;
  summary.iterations += static_cast<int>(solver_summary.iterations.size());
  summary.initial_cost = solver_summary.initial_cost;
  summary.final_cost = solver_summary.final_cost;
  summary.num_robot_poses = static_cast<int>(s.graph.nodes.size());
  summary.num_cameras = static_cast<int>(s.graph.cameras.size());
  summary.num_corner_residuals = problem.num_corner_residuals();
  summary.num_pose_residuals = problem.num_pose_residuals();
  summary.num_odometry_residuals = problem.num_odometry_residuals();
  for (auto& node : s.graph.nodes) node.solved = true;
  for (auto& camera : s.graph.cameras) camera.solved = true;

  if (s.options.compute_covariance) {
    const auto covariance_start = std::chrono::steady_clock::now();
    SmootherMarginals marginals;
    std::string message;
    summary.covariance_ok =
        ComputeMarginals(problem, s.graph, static_cast<int>(s.graph.nodes.size()) - 1, s.options,
                         &marginals, &message);
    summary.covariance_seconds = SecondsSince(covariance_start);
    if (summary.covariance_ok) {
      s.robot_covariance = marginals.robot;
      s.camera_covariance = marginals.cameras;
      s.robot_camera_covariance = marginals.robot_camera;
      for (std::size_t c = 0; c < s.graph.cameras.size(); ++c) {
        // A camera with fixed intrinsics reports zero: they are not estimated.
        s.intrinsics_covariance[c] = problem.IntrinsicsInProblem(static_cast<int>(c))
                                         ? marginals.intrinsics[c]
                                         : IntrinsicsCovariance::Zero();
      }
    } else {
      summary.message += "; " + message + ": covariances are the previous prediction";
    }
  }
  s.summary = summary;
  return summary;
}

const SmootherSummary& NetworkSmoother::LastSummary() const { return impl_->summary; }

Eigen::MatrixXd NetworkSmoother::CamerasCovariance(const std::vector<int>& cams) const {
  Impl& s = *impl_;
  std::vector<int> indices;
  for (int cam : cams) {
    const int c = s.CameraIndex(cam, "NetworkSmoother::CamerasCovariance");
    if (!s.graph.cameras[c].solved) {
      throw std::invalid_argument("NetworkSmoother::CamerasCovariance: camera " +
                                  std::to_string(cam) + " has not been through a solve");
    }
    if (std::find(indices.begin(), indices.end(), c) != indices.end()) {
      // ceres::Covariance takes each pair of blocks once.
      throw std::invalid_argument("NetworkSmoother::CamerasCovariance: camera " +
                                  std::to_string(cam) + " is asked for twice");
    }
    indices.push_back(c);
  }
  SmootherProblem problem(s.graph, s.options, MainKind(s.options));
  Eigen::MatrixXd joint;
  std::string message;
  if (!ComputeCamerasCovariance(problem, s.graph, indices, s.options, &joint, &message)) {
    throw std::runtime_error("NetworkSmoother::CamerasCovariance: " + message);
  }
  return joint;
}

std::vector<Mat3> NetworkSmoother::RobotCovariances(const std::vector<std::int64_t>& times_ns) {
  Impl& s = *impl_;
  std::vector<int> node_of_time;
  for (std::int64_t t : times_ns) {
    // The latest step at that time (zero-length steps share a time).
    const auto it =
        std::upper_bound(s.graph.steps.begin(), s.graph.steps.end(), t,
                         [](std::int64_t value, const auto& step) { return value < step.t_ns; });
    if (it == s.graph.steps.begin() || std::prev(it)->t_ns != t) {
      throw std::invalid_argument("NetworkSmoother::RobotCovariances: no pose at " +
                                  std::to_string(t) + " ns");
    }
    const auto& step = *std::prev(it);
    if (step.distance_m != 0.0 || step.turn_rad != 0.0) {
      throw std::invalid_argument("NetworkSmoother::RobotCovariances: the pose at " +
                                  std::to_string(t) +
                                  " ns is between keyframes, not a variable (solve first, or "
                                  "ask for a keyframe time)");
    }
    node_of_time.push_back(step.node);
  }
  std::vector<int> nodes = node_of_time;
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  SmootherProblem problem(s.graph, s.options, MainKind(s.options));
  std::vector<Mat3> marginals;
  std::string message;
  if (!ComputeRobotMarginals(problem, s.graph, nodes, s.options, &marginals, &message)) {
    throw std::runtime_error("NetworkSmoother::RobotCovariances: " + message);
  }
  std::vector<Mat3> result;
  for (int node : node_of_time) {
    const auto pos = std::lower_bound(nodes.begin(), nodes.end(), node) - nodes.begin();
    result.push_back(marginals[pos]);
  }
  return result;
}

}  // namespace camnet
