#include "camnet/estimation/smoother/sparse_solver_options.h"

#include <ceres/types.h>

#include <stdexcept>

#include "camnet/core/limits.h"
namespace camnet {

void SparseSolverOptions::Validate() const {
  limits::CheckThreadCount("SparseSolverOptions.num_threads", num_threads);
  const ceres::SparseLinearAlgebraLibraryType library =
      backend == SparseBackend::kSuiteSparse ? ceres::SUITE_SPARSE : ceres::EIGEN_SPARSE;
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(library)) {
    throw std::invalid_argument("SparseSolverOptions.backend " + ToString(backend) +
                                " is not available in this Ceres build");
  }
  if (ordering == SparseOrdering::kCholmodPostordered && backend != SparseBackend::kSuiteSparse) {
    throw std::invalid_argument(
        "SparseSolverOptions.ordering cholmod_postordered needs backend suite_sparse");
  }
}

std::string ToString(SparseBackend backend) {
  return backend == SparseBackend::kSuiteSparse ? "suite_sparse" : "eigen_sparse";
}

std::string ToString(SparseOrdering ordering) {
  switch (ordering) {
    case SparseOrdering::kBlockAmd:
      return "block_amd";
    case SparseOrdering::kCholmodPostordered:
      return "cholmod_postordered";
    case SparseOrdering::kNatural:
      return "natural";
  }
  return "?";
}

SparseBackend ParseSparseBackend(const std::string& name) {
  if (name == "suite_sparse") return SparseBackend::kSuiteSparse;
  if (name == "eigen_sparse") return SparseBackend::kEigenSparse;
  throw std::invalid_argument("unknown sparse backend '" + name +
                              "' (expected suite_sparse or eigen_sparse)");
}

SparseOrdering ParseSparseOrdering(const std::string& name) {
  if (name == "block_amd") return SparseOrdering::kBlockAmd;
  if (name == "cholmod_postordered") return SparseOrdering::kCholmodPostordered;
  if (name == "natural") return SparseOrdering::kNatural;
  throw std::invalid_argument("unknown sparse ordering '" + name +
                              "' (expected block_amd, cholmod_postordered or natural)");
}

}  // namespace camnet
