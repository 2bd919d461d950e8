#pragma once
// Marginal covariances of a solved SmootherProblem through ceres::Covariance, in camnet's
// tangents: robot (x, y, theta), camera poses in the ⊞ tangent (dt, dphi) — the smoother's
// Pose3 manifold has exactly that tangent, so no factor-2 conversion of Ceres' quaternion
// tangent is involved — and intrinsics in IntrinsicsVector order (zero for fixed entries).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/smoother/smoother_problem.h"

namespace camnet::smoother_internal {

struct SmootherMarginals {
  Mat3 robot = Mat3::Zero();                              // the chosen robot node
  std::vector<Mat6> cameras;                              // per camera (graph order)
  std::vector<Eigen::Matrix<double, 3, 6>> robot_camera;  // cross terms robot x camera
  std::vector<IntrinsicsCovariance> intrinsics;           // per camera (zero when fixed)
};

// The marginals of node `robot_node` and of every camera. Returns false (and says why in
// *message) when Ceres finds the Jacobian rank deficient or fails otherwise.
bool ComputeMarginals(SmootherProblem& problem, SmootherGraph& graph, int robot_node,
                      const SmootherOptions& options, SmootherMarginals* marginals,
                      std::string* message);

// The 6n x 6n joint covariance of the given cameras (graph indices), cross terms included.
bool ComputeCamerasCovariance(SmootherProblem& problem, SmootherGraph& graph,
                              const std::vector<int>& cameras, const SmootherOptions& options,
                              Eigen::MatrixXd* joint, std::string* message);

// The 3x3 marginals of the given robot nodes.
bool ComputeRobotMarginals(SmootherProblem& problem, SmootherGraph& graph,
                           const std::vector<int>& nodes, const SmootherOptions& options,
                           std::vector<Mat3>* marginals, std::string* message);

}  // namespace camnet::smoother_internal
