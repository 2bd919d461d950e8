#pragma once
// Translates SparseSolverOptions into Ceres' solver options (private: Ceres types stay out of
// include/). Used by the pose-graph optimizer; the camera-network smoother can use it too.

#include <ceres/solver.h>

#include <vector>

#include "camnet/estimation/smoother/sparse_solver_options.h"

namespace camnet {

// Sets SPARSE_NORMAL_CHOLESKY with the chosen library, ordering and threads.
// `blocks_in_order` lists every parameter block of the problem in the order kNatural should
// eliminate them (ignored by the other orderings).
void ApplySparseSolverOptions(const SparseSolverOptions& sparse,
                              const std::vector<double*>& blocks_in_order,
                              ceres::Solver::Options* options);

}  // namespace camnet
