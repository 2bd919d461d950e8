#pragma once
// The one place where a factor's noise model becomes a whitening matrix.
//
// A factor with raw error e and information Λ (= Σ⁻¹) contributes eᵀΛe to χ². Ceres minimizes
// ½‖r‖², so the residual must be r = U e with UᵀU = Λ, i.e. U is the UPPER Cholesky factor of
// the information (Λ = LLᵀ, U = Lᵀ). Ceres' pose_graph_2d/3d examples use the lower factor L
// instead, which weights the error by LᵀL ≠ Λ whenever Λ is not diagonal.
//
// Every factor in estimation/smoother/ stores such a U and applies it with Whiten(); callers
// build U with SqrtInformationFromInformation (g2o files carry Λ) or
// SqrtInformationFromCovariance (odometry, PnP and pixel noise carry Σ).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace camnet {

namespace internal {

template <int N>
void CheckSymmetricFinite(const Eigen::Matrix<double, N, N>& m, const char* what) {
  if (!m.allFinite()) {
    throw std::invalid_argument(std::string(what) + " has a non-finite entry");
  }
  const double scale = m.cwiseAbs().maxCoeff();
  // Relative tolerance: g2o files print the upper triangle with ~6 digits and fill the rest, so
  // only a real asymmetry (a transposed or garbled matrix) trips this.
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw std::invalid_argument(std::string(what) + " is not symmetric");
  }
}

}  // namespace internal

// U upper triangular with UᵀU = information. Throws std::invalid_argument unless the matrix
// is finite, symmetric and positive definite.
template <int N>
Eigen::Matrix<double, N, N> SqrtInformationFromInformation(
    const Eigen::Matrix<double, N, N>& information) {
  internal::CheckSymmetricFinite<N>(information, "information matrix");
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(information);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("information matrix is not positive definite");
  }
  return llt.matrixU();
}

// U upper triangular with UᵀU = covariance⁻¹ (so U Σ Uᵀ = I). Throws std::invalid_argument
// unless the covariance is finite, symmetric and positive definite.
template <int N>
Eigen::Matrix<double, N, N> SqrtInformationFromCovariance(
    const Eigen::Matrix<double, N, N>& covariance) {
  internal::CheckSymmetricFinite<N>(covariance, "covariance matrix");
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(covariance);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("covariance matrix is not positive definite");
  }
  Eigen::Matrix<double, N, N> information = llt.solve(Eigen::Matrix<double, N, N>::Identity());
  information = 0.5 * (information + information.transpose()).eval();
  return SqrtInformationFromInformation<N>(information);
}

// residual = U * error, for double and ceres::Jet. Any U with UᵀU = Λ gives the same ‖r‖²,
// so the full product is taken (a caller's U need not be triangular). `error` and `residual`
// may not alias.
template <int N, typename T>
void Whiten(const Eigen::Matrix<double, N, N>& sqrt_information, const T* error, T* residual) {
  for (int r = 0; r < N; ++r) {
    T sum = T(0);
    for (int c = 0; c < N; ++c) sum += sqrt_information(r, c) * error[c];
    residual[r] = sum;
  }
}

}  // namespace camnet
