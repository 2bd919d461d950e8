#include "camnet/io/nearest_positive_definite.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace camnet {

PositiveDefiniteRepair NearestPositiveDefinite(const Eigen::MatrixXd& a, double relative_floor) {
  if (a.rows() != a.cols() || a.rows() == 0) {
    throw std::invalid_argument("NearestPositiveDefinite: the matrix must be square, got " +
                                std::to_string(a.rows()) + "x" + std::to_string(a.cols()));
  }
  if (!a.allFinite()) throw std::invalid_argument("NearestPositiveDefinite: non-finite entry");
  if (!(relative_floor > 0.0 && relative_floor < 1.0)) {
    throw std::invalid_argument("NearestPositiveDefinite: relative_floor must be in (0, 1)");
  }
  const Eigen::MatrixXd symmetric = (a + a.transpose()) / 2;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(symmetric);
  if (eig.info() != Eigen::Success) {
    throw std::invalid_argument("NearestPositiveDefinite: the eigen-decomposition failed");
  }
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double largest = lambda.maxCoeff();
  if (!(largest > 0.0)) {
    throw std::invalid_argument("NearestPositiveDefinite: no eigenvalue is positive (largest " +
                                std::to_string(largest) +
                                "): the matrix carries no information to repair towards");
  }
  PositiveDefiniteRepair r;
  r.floor = relative_floor * largest;
  r.min_eigenvalue = lambda.minCoeff();
  const bool symmetric_input = (a - symmetric).cwiseAbs().maxCoeff() == 0.0;
  if (symmetric_input && r.min_eigenvalue >= r.floor) {
    r.matrix = a;
    return r;
  }
  const Eigen::VectorXd clipped = lambda.cwiseMax(r.floor);
  r.matrix = eig.eigenvectors() * clipped.asDiagonal() * eig.eigenvectors().transpose();
  // Exactly symmetric (the product above is symmetric only to rounding).
  r.matrix = ((r.matrix + r.matrix.transpose()) / 2).eval();
  r.frobenius_change = (r.matrix - a).norm();
  r.changed = true;
  return r;
}

}  // namespace camnet
