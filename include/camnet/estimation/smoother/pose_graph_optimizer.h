#pragma once
// `camnet posegraph`: optimize an SE(2) or SE(3) pose graph (g2o file) with the smoother's
// factors (Pose2BetweenFactor / Pose3BetweenFactor) and manifolds, Levenberg-Marquardt with
// sparse Cholesky on the normal equations.
//
// Gauge: the vertices in the file's FIX lines are held constant; without FIX lines, the anchor
// (lowest id) is. Holding a vertex rather than adding a prior leaves the objective exactly the
// benchmark's.

#include <limits>
#include <string>

#include "camnet/core/pose_graph.h"
#include "camnet/estimation/smoother/pose_graph_options.h"

namespace camnet {

struct PoseGraphSummary {
  int num_vertices = 0;
  int num_edges = 0;
  int num_fixed = 0;
  // Objectives at the file's VERTEX estimates (NaN when the file has none), after the
  // initialization, and at the solution (pose_graph_objective.h).
  double file_half_chi2 = std::numeric_limits<double>::quiet_NaN();
  double file_sesync = std::numeric_limits<double>::quiet_NaN();
  double initial_half_chi2 = 0.0;
  double initial_sesync = 0.0;
  double final_half_chi2 = 0.0;
  double final_sesync = 0.0;
  int iterations = 0;                   // Levenberg-Marquardt iterations (including rejected)
  double initialization_seconds = 0.0;  // wall time of the initializer
  double solve_seconds = 0.0;           // wall time of Ceres' Solve, of which:
  double linear_solver_seconds = 0.0;   //   factorizing and solving the normal equations
  double evaluation_seconds = 0.0;      //   residuals and Jacobians
  bool converged = false;               // Ceres reported CONVERGENCE
  std::string termination;              // Ceres' message
};

// Initializes (options.initialization) and optimizes the graph's poses in place. Throws
// std::invalid_argument for invalid options, kFile on a file without VERTEX lines, or a graph
// the initializers refuse (pose_graph_initialization.h).
PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph2d* graph);
PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph3d* graph);
PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph* graph);

}  // namespace camnet
