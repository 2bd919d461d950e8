#pragma once
// Input checks shared by the EKF's entry points: a covariance handed to the filter must be
// finite, symmetric and positive semi-definite, or the filter's own P stops being one.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace camnet {

// Throws std::invalid_argument starting with `what` unless C is finite, symmetric to
// `symmetry_tolerance` (relative to its largest entry) and positive semi-definite (no LDL^T
// pivot below -symmetry_tolerance * max|C|).
template <typename Derived>
void CheckCovariance(const Eigen::MatrixBase<Derived>& C, const std::string& what,
                     double symmetry_tolerance) {
  if (!C.allFinite()) throw std::invalid_argument(what + " has non-finite entries");
  const double scale = C.cwiseAbs().maxCoeff();
  const double asymmetry = (C - C.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > symmetry_tolerance * scale) {
    throw std::invalid_argument(
        what + " is not symmetric (max |C - C^T| = " + std::to_string(asymmetry) + ")");
  }
  // LDL^T with pivoting: cheap enough for every update (an eigen-decomposition is not), and
  // a negative pivot beyond rounding means an eigenvalue below zero.
  using Matrix = typename Derived::PlainObject;
  const Eigen::LDLT<Matrix> ldlt(Matrix(0.5 * (C + C.transpose())));
  const double min_pivot = ldlt.vectorD().minCoeff();
  if (ldlt.info() != Eigen::Success || min_pivot < -symmetry_tolerance * scale) {
    throw std::invalid_argument(what + " is not positive semi-definite (pivot " +
                                std::to_string(min_pivot) + ")");
  }
}

}  // namespace camnet
