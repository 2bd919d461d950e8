#pragma once
// Marginal covariances of a solved SmootherProblem in camnet's tangents: robot (x, y, theta),
// camera poses in the ⊞ tangent (dt, dphi) — the smoother's Pose3 manifold has exactly that
// tangent, so no factor-2 conversion of Ceres' quaternion tangent is involved — and intrinsics
// in IntrinsicsVector order (zero for fixed entries). Either from one sparse Cholesky
// factorization with the blocks asked for ordered last (block_marginals.h, the default) or
// from ceres::Covariance (SPARSE_QR or DENSE_SVD), as SmootherOptions::covariance_algorithm
// says.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/smoother/block_marginals.h"
#include "estimation/smoother/smoother_problem.h"

namespace camnet::smoother_internal {

struct SmootherMarginals {
  Mat3 robot = Mat3::Zero();                              // the chosen robot node
  std::vector<Mat6> cameras;                              // per camera (graph order)
  std::vector<Eigen::Matrix<double, 3, 6>> robot_camera;  // cross terms robot x camera
  std::vector<IntrinsicsCovariance> intrinsics;           // per camera (zero when fixed)
};

// The marginals of node `robot_node` and of every camera. Returns false (and says why in
// *message) when the Jacobian is rank deficient or the computation fails otherwise. With
// kSparseCholesky, *factored (if not null) keeps the factorization: the joint covariance of
// every camera pose, intrinsics block and the robot node, cross terms included.
bool ComputeMarginals(SmootherProblem& problem, SmootherGraph& graph, int robot_node,
                      const SmootherOptions& options, SmootherMarginals* marginals,
                      BlockMarginals* factored, std::string* message);

// The joint covariance of the given robot nodes (rows first, 3 each) and cameras' poses (6
// each, graph indices), cross terms included. A constant node (the gauge) has zero rows.
bool ComputeJointCovariance(SmootherProblem& problem, SmootherGraph& graph,
                            const std::vector<int>& nodes, const std::vector<int>& cameras,
                            const SmootherOptions& options, Eigen::MatrixXd* joint,
                            std::string* message);

// The same, read from a factorization that holds every block asked for (ComputeMarginals').
Eigen::MatrixXd JointCovarianceFrom(const BlockMarginals& factored, SmootherGraph& graph,
                                    const std::vector<int>& nodes, const std::vector<int>& cameras);

}  // namespace camnet::smoother_internal
