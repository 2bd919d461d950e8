#include "estimation/smoother/smoother_intrinsics_prior.h"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <vector>

namespace camnet::smoother_internal {

IntrinsicsPriorFactor::IntrinsicsPriorFactor(const IntrinsicsVector& mean,
                                             const IntrinsicsCovariance& covariance,
                                             const std::array<bool, kNumIntrinsics>& free)
    : mean_(mean), sqrt_information_(IntrinsicsCovariance::Zero()) {
  std::vector<int> index;
  for (int i = 0; i < kNumIntrinsics; ++i) {
    if (free[i]) index.push_back(i);
  }
  const int n = static_cast<int>(index.size());
  if (n == 0) return;
  Eigen::MatrixXd sub(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) sub(a, b) = covariance(index[a], index[b]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (sub + sub.transpose()));
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(
        "intrinsics prior: the covariance of the free intrinsics is not positive definite");
  }
  Eigen::MatrixXd information = llt.solve(Eigen::MatrixXd::Identity(n, n));
  information = 0.5 * (information + information.transpose()).eval();
  const Eigen::LLT<Eigen::MatrixXd> info_llt(information);
  if (info_llt.info() != Eigen::Success) {
    throw std::invalid_argument("intrinsics prior: information is not positive definite");
  }
  const Eigen::MatrixXd U = info_llt.matrixU();
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) sqrt_information_(index[a], index[b]) = U(a, b);
  }
}

bool IntrinsicsPriorFactor::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const Eigen::Map<const IntrinsicsVector> k(parameters[0]);
  Eigen::Map<IntrinsicsVector> r(residuals);
  r = sqrt_information_ * (k - mean_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    // Ceres wants row-major Jacobians.
    Eigen::Map<Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics, Eigen::RowMajor>> J(
        jacobians[0]);
    J = sqrt_information_;
  }
  return true;
}

}  // namespace camnet::smoother_internal
