#pragma once
// One Ceres problem over a SmootherGraph: which blocks are variables, which factor ties them,
// which manifold moves them, and how it is solved. It works in place on the graph's blocks.
// Extend() adds what the graph recorded since the problem was built (new nodes with their
// odometry, new cameras, new observations), so an incremental re-solve adds only the new
// residual blocks instead of rebuilding tens of thousands of them.
//
// Factors (all from estimation/smoother/, whitened by U with UᵀU = Λ):
//   - Pose2BetweenFactor between consecutive nodes: the (composed) odometry increment, Λ from
//     its covariance plus the options' floor;
//   - corner mode: CornerReprojectionFactor per corner, U = I / σ_px, robust loss per corner;
//     pose mode (and observations without corners): CameraRobotPoseFactor, U from Cω;
//   - the gauge: node 0 held constant, or Pose2PriorFactor;
//   - kFreeWithPrior: IntrinsicsPriorFactor per camera.
//
// Every problem is over the whole graph. (A pose-graph warm start of a re-solve over only the
// factors that touch something new, the solved part held constant, cannot close a loop: when the
// robot comes back to a part of the map that its drift put metres away, the new poses are torn
// between the two ends of the loop, and the corner stage starts from that.)

#include <array>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "camnet/estimation/smoother/smoother_options.h"
#include "estimation/smoother/smoother_graph.h"

namespace camnet::smoother_internal {

enum class ProblemKind {
  kCorners,        // reprojection residuals (with the 6-DOF fallback for pose-only observations)
  kRelativePoses,  // 6-DOF residuals only
};

// The loose prior on the first pose while it is solved free (1σ): weak next to any factor, so
// it shapes the iterations, not the answer (which the rigid move afterwards makes exact).
inline constexpr double kLooseGaugeSigmaM = 100.0;
inline constexpr double kLooseGaugeSigmaRad = 10.0;

class SmootherProblem {
 public:
  // Throws std::invalid_argument when kFreeWithPrior meets a camera without a prior, or a
  // corner-mode camera has no intrinsics.
  SmootherProblem(SmootherGraph& graph, const SmootherOptions& options, ProblemKind kind);
  ~SmootherProblem();
  SmootherProblem(const SmootherProblem&) = delete;
  SmootherProblem& operator=(const SmootherProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }

  // Adds the nodes, cameras and observations the graph recorded since construction or the
  // last Extend.
  void Extend();

  // Levenberg-Marquardt with the options' linear solver. With a constant gauge the first pose
  // is set free during the solve, held only by a loose prior (kLooseGaugeSigma*), and the
  // answer is then moved rigidly so that the first pose is the world frame's definition again.
  // Every factor but that prior is invariant to a rigid motion of the whole map, so this is
  // the optimum of holding the first pose, reached in fewer iterations: a turn of the map
  // about the first pose, which the odometry before the first camera leaves weakly
  // determined, no longer has to be followed on an arc through the whole map
  // (docs/performance.md, "Iterations"). The first pose is constant again afterwards.
  ceres::Solver::Summary Solve();

  // Whether camera c's intrinsics are a (non-constant) variable of this problem.
  bool IntrinsicsInProblem(int c) const { return intrinsics_free_.at(c); }
  // The blocks of the problem that are variables (not held constant), in the order they were
  // added.
  std::vector<double*> VariableBlocks() const;

  int num_corner_residuals() const { return num_corner_residuals_; }
  int num_pose_residuals() const { return num_pose_residuals_; }
  int num_odometry_residuals() const { return num_odometry_residuals_; }
  // The residual blocks of each kind, in the order they were added (for evaluating parts of the
  // problem, e.g. the corners' residuals at a given point).
  const std::vector<ceres::ResidualBlockId>& corner_blocks() const { return corner_blocks_; }
  const std::vector<ceres::ResidualBlockId>& pose_blocks() const { return pose_blocks_; }
  const std::vector<ceres::ResidualBlockId>& odometry_blocks() const { return odometry_blocks_; }

 private:
  void AddNode(int i);
  void AddCamera(int c);
  void AddObservation(const ObservationRecord& observation);
  // Moves the answer rigidly so that the first pose is the gauge's value (see Solve).
  void SnapGauge();
  // Adds the block once.
  void AddPose2Block(RobotNode& node);
  void AddPose3Block(CameraRecord& camera);
  // The entries of camera c's intrinsics that this problem estimates.
  std::array<bool, kNumIntrinsics> FreeIntrinsics(const CameraRecord& camera) const;

  SmootherGraph& graph_;
  const SmootherOptions& options_;
  ProblemKind kind_;
  // Shared by many blocks and residuals, so the problem must not own (and delete) them: the
  // problem is declared after them and destroyed first.
  std::unique_ptr<ceres::Manifold> pose2_manifold_;
  std::unique_ptr<ceres::Manifold> pose3_manifold_;
  std::vector<std::unique_ptr<ceres::Manifold>> intrinsics_manifolds_;
  std::unique_ptr<ceres::LossFunction> corner_loss_;
  std::unique_ptr<ceres::LossFunction> pose_loss_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<bool> intrinsics_free_;
  double* loose_gauge_ = nullptr;  // the first pose while it is held loosely (see Solve)
  // How much of the graph is in the problem.
  std::size_t nodes_added_ = 0;
  std::size_t cameras_added_ = 0;
  std::size_t observations_added_ = 0;
  int num_corner_residuals_ = 0;
  int num_pose_residuals_ = 0;
  int num_odometry_residuals_ = 0;
  std::vector<ceres::ResidualBlockId> corner_blocks_;
  std::vector<ceres::ResidualBlockId> pose_blocks_;
  std::vector<ceres::ResidualBlockId> odometry_blocks_;
};

}  // namespace camnet::smoother_internal
