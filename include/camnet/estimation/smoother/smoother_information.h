#pragma once
// The Fisher information of the smoother's problem at its current estimate: Λ = JᵀJ with J the
// Jacobian of every whitened residual (corners, odometry, the 6-DOF factors) on the tangents
// the smoother moves its variables in, without the robust loss. For Gaussian noise of the
// modelled size, evaluated at the true state of a simulation with the noise-free measurement
// models (pipeline/cramer_rao.h does that), Λ⁻¹ is the Cramér–Rao bound of the problem as the
// smoother poses it. docs/accuracy.md has the derivation.
//
// Columns, in order: the robot pose variables (3 each: x, y, theta), node by node (the first
// node is absent when the gauge holds it constant), then per camera, in the smoother's order,
// its pose (6, the box-plus tangent (dt, dphi)) and its estimated intrinsics (the free entries
// of [fx fy cx cy k1 k2 p1 p2 k3], in that order). The robot part couples only consecutive
// poses: the layout ChainMapCovariance inverts.

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/SparseCore>

#include "camnet/camera/camera_model.h"

namespace camnet {

struct SmootherInformation {
  Eigen::SparseMatrix<double> information;  // JᵀJ, symmetric, both triangles stored

  // Robot pose variables: chain block b is node chain_nodes[b].
  std::vector<int> chain_nodes;
  std::vector<std::int64_t> node_times_ns;  // every node's time, variable or not
  // The node of every recorded step (the start, then one per Propagate), in
  // NetworkSmoother::Trajectory() order, and whether the step's pose is that node's (always in
  // kEveryStep mode; between keyframes it is not).
  std::vector<int> step_nodes;
  std::vector<bool> step_on_node;

  struct Camera {
    int cam = -1;
    int pose_column = -1;        // first of its 6 pose columns
    int intrinsics_column = -1;  // first of its free intrinsics' columns; -1 when none is free
    std::array<bool, kNumIntrinsics> intrinsics_free{};
  };
  std::vector<Camera> cameras;

  int num_corner_residuals = 0;  // 2-vector reprojection residuals
  int num_pose_residuals = 0;    // 6-DOF camera-robot residuals
  int num_odometry_residuals = 0;
  // sqrt(mean of the squared pixel error over every corner coordinate) at the estimate, without
  // the whitening: at the truth, the corner noise the data actually carry. NaN without corners.
  double corner_residual_rms_px = std::numeric_limits<double>::quiet_NaN();

  int NumChainBlocks() const { return static_cast<int>(chain_nodes.size()); }
  // The chain block of node `node`, or -1 when that node is not a variable.
  int ChainBlockOfNode(int node) const;
};

}  // namespace camnet
