#pragma once
// The nearest positive-definite matrix to a square one, in the Frobenius norm (Higham,
// "Computing a nearest symmetric positive semidefinite matrix", Linear Algebra Appl. 103,
// 1988): with the symmetric part B = (A + Aᵀ)/2 = V diag(λ) Vᵀ, the nearest symmetric matrix
// whose eigenvalues are all >= ε is V diag(max(λ, ε)) Vᵀ. Higham's theorem is for ε = 0
// (semidefinite); the set {X = Xᵀ, λ_min(X) >= ε} is εI + (the PSD cone), so the same clipping
// at ε is its Frobenius projection. ε > 0 makes the result invertible, which an information
// matrix must be. docs/reliability.md gives the choice of ε for g2o files.

#include <Eigen/Core>

namespace camnet {

struct PositiveDefiniteRepair {
  Eigen::MatrixXd matrix;         // the repaired matrix (symmetric, eigenvalues >= floor)
  double floor = 0.0;             // ε used
  double min_eigenvalue = 0.0;    // of the symmetric part before the repair
  double frobenius_change = 0.0;  // |A_repaired - A|_F (the asymmetric part of A included)
  bool changed = false;           // false: A was symmetric with every eigenvalue >= ε
};

// ε = relative_floor x the largest eigenvalue of the symmetric part. Throws
// std::invalid_argument for a non-square, empty or non-finite matrix, relative_floor outside
// (0, 1), or a symmetric part with no positive eigenvalue (there is no scale to repair
// towards: such a matrix carries no information in any direction).
PositiveDefiniteRepair NearestPositiveDefinite(const Eigen::MatrixXd& a, double relative_floor);

}  // namespace camnet
