#pragma once
// One Ceres problem over a SmootherGraph: which blocks are variables, which factor ties them,
// which manifold moves them, and how it is solved. Built fresh at every solve from the graph
// (cheap next to the solve itself), it works in place on the graph's blocks.
//
// Factors (all from estimation/smoother/, whitened by U with UᵀU = Λ):
//   - Pose2BetweenFactor between consecutive nodes: the (composed) odometry increment, Λ from
//     its covariance plus the options' floor;
//   - corner mode: CornerReprojectionFactor per corner, U = I / σ_px, robust loss per corner;
//     pose mode (and observations without corners): CameraRobotPoseFactor, U from Cω;
//   - the gauge: node 0 held constant, or Pose2PriorFactor;
//   - kFreeWithPrior: IntrinsicsPriorFactor per camera.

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

class SmootherProblem {
 public:
  // Throws std::invalid_argument when kFreeWithPrior meets a camera without a prior, or a
  // corner-mode camera has no intrinsics.
  SmootherProblem(SmootherGraph& graph, const SmootherOptions& options, ProblemKind kind);
  ~SmootherProblem();
  SmootherProblem(const SmootherProblem&) = delete;
  SmootherProblem& operator=(const SmootherProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }

  // Levenberg-Marquardt with the options' linear solver.
  ceres::Solver::Summary Solve() const;

  // Whether camera c's intrinsics are a (non-constant) variable of this problem.
  bool IntrinsicsInProblem(int c) const { return intrinsics_free_.at(c); }

  int num_corner_residuals() const { return num_corner_residuals_; }
  int num_pose_residuals() const { return num_pose_residuals_; }
  int num_odometry_residuals() const { return num_odometry_residuals_; }

 private:
  void AddRobotNodes();
  void AddCameras();
  void AddObservations();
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
  int num_corner_residuals_ = 0;
  int num_pose_residuals_ = 0;
  int num_odometry_residuals_ = 0;
};

}  // namespace camnet::smoother_internal
