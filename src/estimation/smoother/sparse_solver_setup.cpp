#include "estimation/smoother/sparse_solver_setup.h"

#include <ceres/ordered_groups.h>

#include <memory>

namespace camnet {

void ApplySparseSolverOptions(const SparseSolverOptions& sparse,
                              const std::vector<double*>& blocks_in_order,
                              ceres::Solver::Options* options) {
  sparse.Validate();
  options->linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options->sparse_linear_algebra_library_type =
      sparse.backend == SparseBackend::kSuiteSparse ? ceres::SUITE_SPARSE : ceres::EIGEN_SPARSE;
  options->num_threads = sparse.num_threads;
  options->use_postordering = sparse.ordering == SparseOrdering::kCholmodPostordered;
  options->linear_solver_ordering.reset();
  if (sparse.ordering == SparseOrdering::kNatural) {
    // One group per block, in order: Ceres must then eliminate them exactly in this order.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (std::size_t k = 0; k < blocks_in_order.size(); ++k) {
      ordering->AddElementToGroup(blocks_in_order[k], static_cast<int>(k));
    }
    options->linear_solver_ordering = ordering;
  }
}

}  // namespace camnet
