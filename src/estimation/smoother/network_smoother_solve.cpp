// Solving the recorded run and recovering its marginal covariances.

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/geometry/pose2.h"
#include "estimation/smoother/smoother_chordal.h"
#include "estimation/smoother/smoother_covariance.h"
#include "estimation/smoother/smoother_impl.h"
#include "estimation/smoother/smoother_problem.h"
#include "estimation/smoother/smoother_start.h"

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

SmootherProblem& NetworkSmoother::Impl::Problem() {
  if (!problem) {
    problem = std::make_unique<SmootherProblem>(graph, options, MainKind(options));
  } else {
    problem->Extend();
  }
  return *problem;
}

SmootherSummary NetworkSmoother::Solve() {
  Impl& s = *impl_;
  // The latest pose becomes a variable, so that the robot covariance now is a marginal.
  s.NodeAtCurrentTime();
  SmootherSummary summary;
  const auto start = std::chrono::steady_clock::now();

  const bool new_camera = std::any_of(s.graph.cameras.begin(), s.graph.cameras.end(),
                                      [](const auto& camera) { return !camera.solved; });
  const bool first_solve = !s.graph.nodes.front().solved;
  // A new camera can close a loop: the robot back at a part of the map that its drift put
  // metres away. The start then comes from the measurements alone, as on the first solve (unless
  // SetInitialEstimate gave that one), not from the drifted predecessor.
  if (s.options.chordal_start && s.options.initialization != SmootherInitialization::kFilter &&
      (first_solve ? !s.initial_estimate_given : new_camera)) {
    // Where it fails (a camera the graph cannot reach), the recorded start stays.
    smoother_internal::InitializeChordal(&s.graph, s.options);
  }
  if (MainKind(s.options) == ProblemKind::kCorners && s.options.pose_graph_warm_start &&
      new_camera) {
    // The whole pose graph: what is new may move what is solved (a loop closing).
    SmootherProblem warm(s.graph, s.options, ProblemKind::kRelativePoses);
    const ceres::Solver::Summary warm_summary = warm.Solve();
    summary.iterations += static_cast<int>(warm_summary.iterations.size());
  }
  // A node whose corners the start leaves behind their camera is re-placed first (only a solve
  // moves the estimate; a marginals query reads it as it is).
  if (MainKind(s.options) == ProblemKind::kCorners &&
      smoother_internal::PlaceNodesWhereCornersEvaluate(&s.graph) > 0) {
    ++s.generation;
  }
  SmootherProblem& problem = s.Problem();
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
  summary.main_iterations = static_cast<int>(solver_summary.iterations.size());
  summary.main_seconds = solver_summary.total_time_in_seconds;
  summary.main_evaluation_seconds = solver_summary.residual_evaluation_time_in_seconds +
                                    solver_summary.jacobian_evaluation_time_in_seconds;
  summary.main_linear_solver_seconds = solver_summary.linear_solver_time_in_seconds;
  summary.initial_cost = solver_summary.initial_cost;
  summary.final_cost = solver_summary.final_cost;
  summary.num_robot_poses = static_cast<int>(s.graph.nodes.size());
  summary.num_cameras = static_cast<int>(s.graph.cameras.size());
  summary.num_corner_residuals = problem.num_corner_residuals();
  summary.num_pose_residuals = problem.num_pose_residuals();
  summary.num_odometry_residuals = problem.num_odometry_residuals();
  for (auto& node : s.graph.nodes) node.solved = true;
  for (auto& camera : s.graph.cameras) camera.solved = true;
  // The estimate moved: an earlier factorization is stale.
  ++s.generation;
  s.factored = smoother_internal::BlockMarginals();

  if (s.options.compute_covariance) {
    const auto covariance_start = std::chrono::steady_clock::now();
    SmootherMarginals marginals;
    std::string message;
    const int robot_node = static_cast<int>(s.graph.nodes.size()) - 1;
    summary.covariance_ok = ComputeMarginals(problem, s.graph, robot_node, s.options, &marginals,
                                             &s.factored, &message);
    summary.covariance_seconds = SecondsSince(covariance_start);
    if (summary.covariance_ok) {
      s.factored_generation = s.generation;
      s.factored_node = robot_node;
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
      s.factored = smoother_internal::BlockMarginals();
      summary.message += "; " + message + ": covariances are the previous prediction";
    }
  }
  s.summary = summary;
  return summary;
}

const SmootherSummary& NetworkSmoother::LastSummary() const { return impl_->summary; }

std::vector<int> NetworkSmoother::Impl::SolvedCameraIndices(const std::vector<int>& cams,
                                                            const char* where) const {
  std::vector<int> indices;
  for (int cam : cams) {
    const int c = CameraIndex(cam, where);
    if (!graph.cameras[c].solved) {
      throw std::invalid_argument(std::string(where) + ": camera " + std::to_string(cam) +
                                  " has not been through a solve");
    }
    if (std::find(indices.begin(), indices.end(), c) != indices.end()) {
      throw std::invalid_argument(std::string(where) + ": camera " + std::to_string(cam) +
                                  " is asked for twice");
    }
    indices.push_back(c);
  }
  return indices;
}

Eigen::MatrixXd NetworkSmoother::Impl::JointCovariance(const std::vector<int>& nodes,
                                                       const std::vector<int>& cameras,
                                                       const char* where) {
  const bool nodes_factored =
      std::all_of(nodes.begin(), nodes.end(), [&](int n) { return n == factored_node; });
  if (FactoredIsCurrent() && nodes_factored) {
    return smoother_internal::JointCovarianceFrom(factored, graph, nodes, cameras);
  }
  Eigen::MatrixXd joint;
  std::string message;
  if (!smoother_internal::ComputeJointCovariance(Problem(), graph, nodes, cameras, options, &joint,
                                                 &message)) {
    throw std::runtime_error(std::string(where) + ": " + message);
  }
  return joint;
}

Eigen::MatrixXd NetworkSmoother::CamerasCovariance(const std::vector<int>& cams) const {
  static constexpr char kWhere[] = "NetworkSmoother::CamerasCovariance";
  Impl& s = *impl_;
  return s.JointCovariance({}, s.SolvedCameraIndices(cams, kWhere), kWhere);
}

Eigen::MatrixXd NetworkSmoother::RobotCamerasCovariance(const std::vector<int>& cams) const {
  static constexpr char kWhere[] = "NetworkSmoother::RobotCamerasCovariance";
  Impl& s = *impl_;
  const std::vector<int> cameras = s.SolvedCameraIndices(cams, kWhere);
  const int node = static_cast<int>(s.graph.nodes.size()) - 1;
  Eigen::MatrixXd joint = s.JointCovariance({node}, cameras, kWhere);
  if (s.graph.pending_motion) {
    // The robot has moved on from the latest node by odometry that no factor constrains yet:
    // r = node ∘ pending, so its rows go through the composition's Jacobians (exact to first
    // order, as the EKF's prediction) and the pending odometry adds its own covariance.
    const Pose2 node_pose = Pose2FromBlock(s.graph.nodes.back().pose.data());
    const Mat3 F = ComposeJacobianLeft(node_pose, s.graph.pending);
    const Mat3 G = ComposeJacobianRight(node_pose, s.graph.pending);
    const int n = static_cast<int>(joint.rows());
    Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
    T.topLeftCorner<3, 3>() = F;
    joint = (T * joint * T.transpose()).eval();
    joint.topLeftCorner<3, 3>() += G * s.graph.pending_covariance * G.transpose();
  }
  return 0.5 * (joint + joint.transpose());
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
  const Eigen::MatrixXd joint = s.JointCovariance(nodes, {}, "NetworkSmoother::RobotCovariances");
  std::vector<Mat3> result;
  for (int node : node_of_time) {
    const auto pos = std::lower_bound(nodes.begin(), nodes.end(), node) - nodes.begin();
    result.push_back(joint.block<3, 3>(3 * pos, 3 * pos));
  }
  return result;
}

}  // namespace camnet
