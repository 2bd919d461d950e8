#pragma once
// The sparse linear algebra inside Levenberg-Marquardt, shared by the pose-graph optimizer and
// anything else built on the smoother's factors. Ceres types stay in src/: this header only
// names the choices. Measurements behind the defaults: docs/smoother.md.

#include <string>

namespace camnet {

// Which library factors the normal equations (Ceres SPARSE_NORMAL_CHOLESKY).
enum class SparseBackend {
  kSuiteSparse,  // CHOLMOD (supernodal)
  kEigenSparse,  // Eigen's SimplicialLDLT
};

// The fill-reducing ordering of the parameter blocks.
enum class SparseOrdering {
  // Approximate minimum degree on the block structure, computed by Ceres before the Jacobian
  // is assembled (CAMD for SuiteSparse, Eigen's AMD for Eigen). Ceres' default.
  kBlockAmd,
  // CHOLMOD's own ordering on the scalar matrix, with postordering (SuiteSparse only).
  kCholmodPostordered,
  // The order the blocks were added in (vertex id order for a pose graph): no reordering.
  kNatural,
};

struct SparseSolverOptions {
  SparseBackend backend = SparseBackend::kSuiteSparse;
  SparseOrdering ordering = SparseOrdering::kBlockAmd;
  int num_threads = 1;  // Jacobian evaluation threads (>= 1)

  // Throws std::invalid_argument naming what is wrong (also when SuiteSparse is requested but
  // Ceres was built without it, or kCholmodPostordered is asked of Eigen).
  void Validate() const;
};

// "suite_sparse" | "eigen_sparse" and "block_amd" | "cholmod_postordered" | "natural", for
// command lines and logs. The parsers throw std::invalid_argument listing the valid names.
std::string ToString(SparseBackend backend);
std::string ToString(SparseOrdering ordering);
SparseBackend ParseSparseBackend(const std::string& name);
SparseOrdering ParseSparseOrdering(const std::string& name);

}  // namespace camnet
