#pragma once
// Settings of the pose-graph optimizer (pose_graph_optimizer.h). Validate() names the first
// bad field.

#include <string>

#include "camnet/estimation/smoother/sparse_solver_options.h"

namespace camnet {

// Where the poses start.
enum class PoseGraphInitialization {
  // Chordal relaxation: rotations from the linear least-squares problem on rotation matrices
  // (R_j = R_i R̃_ij), projected onto SO(d), then translations from the linear problem given
  // those rotations. Needs no initial guess and lands in the basin of the global optimum on
  // the benchmarks (docs/smoother.md).
  kChordal,
  // Dead reckoning: compose the measurements along a spanning tree from the anchor that uses
  // edges between consecutive ids (odometry) wherever it can.
  kOdometry,
  // The VERTEX estimates of the file (an error if it has none).
  kFile,
};

// How an edge's g2o information matrix weights the factor's error (pose2_between_factor.h,
// pose3_between_factor.h).
enum class G2oInformationConvention {
  // As g2o defines it, on g2o's own error: the SE(2) translation rows are rotated by the
  // measured angle (exactly g2o's χ²), the SE(3) rotation rows and columns halved, because
  // g2o's vec(q) is θ/2 where the factor has θ (g2o's χ² to first order).
  kG2o,
  // Applied to the factor's error unchanged, as Ceres' pose_graph_2d/3d examples do and as
  // SE-Sync's κ, τ read it (SE(3) rotation information taken on the rotation angle).
  kAsGiven,
};

struct PoseGraphOptions {
  PoseGraphInitialization initialization = PoseGraphInitialization::kChordal;
  G2oInformationConvention information = G2oInformationConvention::kAsGiven;

  int max_iterations = 200;            // Levenberg-Marquardt iterations (>= 1)
  double function_tolerance = 1e-12;   // relative cost decrease that ends the solve (> 0)
  double gradient_tolerance = 1e-12;   // max-norm of the projected gradient that ends it (> 0)
  double parameter_tolerance = 1e-12;  // relative step size that ends it (> 0)
  SparseSolverOptions solver;
  // Print Ceres' per-iteration progress to stdout.
  bool log_progress = false;

  // Throws std::invalid_argument naming the bad field.
  void Validate() const;
};

// "chordal" | "odometry" | "file" and "g2o" | "as_given"; the parsers throw
// std::invalid_argument listing the valid names.
std::string ToString(PoseGraphInitialization initialization);
std::string ToString(G2oInformationConvention convention);
PoseGraphInitialization ParsePoseGraphInitialization(const std::string& name);
G2oInformationConvention ParseG2oInformationConvention(const std::string& name);

}  // namespace camnet
