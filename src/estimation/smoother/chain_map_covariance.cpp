#include "camnet/estimation/smoother/chain_map_covariance.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace camnet {

ChainMapCovariance::ChainMapCovariance(const Eigen::SparseMatrix<double>& information,
                                       int block_size, int num_blocks)
    : k_(block_size), n_(num_blocks) {
  if (k_ < 1 || n_ < 0) {
    throw std::invalid_argument(
        "ChainMapCovariance: block size must be >= 1 and the number of "
        "blocks >= 0");
  }
  const int N = static_cast<int>(information.rows());
  if (information.cols() != N || N < k_ * n_) {
    throw std::invalid_argument("ChainMapCovariance: the information is " +
                                std::to_string(information.rows()) + " x " +
                                std::to_string(information.cols()) + ", too small for " +
                                std::to_string(n_) + " chain blocks of " + std::to_string(k_));
  }
  const int c0 = k_ * n_;
  m_ = N - c0;
  D_.assign(n_, Eigen::MatrixXd::Zero(k_, k_));
  E_.assign(n_, Eigen::MatrixXd::Zero(k_, k_));
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(c0, m_);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(m_, m_);
  for (int col = 0; col < N; ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(information, col); it; ++it) {
      const int row = static_cast<int>(it.row());
      const double v = it.value();
      if (row >= c0 && col >= c0) {
        C(row - c0, col - c0) = v;
      } else if (row < c0 && col >= c0) {
        B(row, col - c0) = v;
      } else if (row < c0 && col < c0) {
        const int bi = row / k_, bj = col / k_;
        if (bi == bj) {
          D_[bi](row % k_, col % k_) = v;
        } else if (bj == bi + 1) {
          E_[bj](row % k_, col % k_) = v;
        } else if (bi != bj + 1) {
          throw std::invalid_argument("ChainMapCovariance: entry (" + std::to_string(row) + ", " +
                                      std::to_string(col) + ") couples chain blocks " +
                                      std::to_string(bi) + " and " + std::to_string(bj) +
                                      ", which are not neighbours");
        }
      }
      // (row >= c0, col < c0) is the transpose of B: read from the upper part.
    }
  }

  // Forward pass: S_i = D_i − E_iᵀ S_{i−1}⁻¹ E_i.
  S_.reserve(n_);
  for (int i = 0; i < n_; ++i) {
    Eigen::MatrixXd S = D_[i];
    if (i > 0) S -= E_[i].transpose() * S_[i - 1].solve(E_[i]);
    S_.emplace_back(0.5 * (S + S.transpose()));
    if (S_.back().info() != Eigen::Success) {
      throw std::runtime_error(
          "ChainMapCovariance: the information is not positive definite at "
          "chain block " +
          std::to_string(i));
    }
  }
  // Backward pass: the diagonal blocks of A⁻¹.
  chain_inverse_.assign(n_, Eigen::MatrixXd());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(k_, k_);
  for (int i = n_ - 1; i >= 0; --i) {
    Eigen::MatrixXd Z = S_[i].solve(I);
    if (i + 1 < n_) {
      const Eigen::MatrixXd G = S_[i].solve(E_[i + 1]);
      Z += G * chain_inverse_[i + 1] * G.transpose();
    }
    chain_inverse_[i] = 0.5 * (Z + Z.transpose());
  }
  // The map: Σ_mm = (C − Bᵀ A⁻¹ B)⁻¹.
  X_ = SolveChain(B);
  Eigen::MatrixXd schur = C - B.transpose() * X_;
  schur = 0.5 * (schur + schur.transpose()).eval();
  if (m_ > 0) {
    const Eigen::LLT<Eigen::MatrixXd> llt(schur);
    if (llt.info() != Eigen::Success) {
      // Name the direction the data do not determine: the smallest eigenvalue's eigenvector,
      // by its largest component.
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(schur);
      Eigen::Index column = 0;
      eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&column);
      throw std::runtime_error(
          "ChainMapCovariance: the information is singular in the map part (smallest "
          "eigenvalue " +
          std::to_string(eig.eigenvalues()(0)) + ", mostly map column " + std::to_string(column) +
          ")");
    }
    map_covariance_ = llt.solve(Eigen::MatrixXd::Identity(m_, m_));
    map_covariance_ = 0.5 * (map_covariance_ + map_covariance_.transpose()).eval();
  } else {
    map_covariance_.resize(0, 0);
  }
}

Eigen::MatrixXd ChainMapCovariance::SolveChain(const Eigen::MatrixXd& Y) const {
  const int r = static_cast<int>(Y.cols());
  // No columns (a map of size 0): nothing to solve. Eigen's blocks of an empty matrix at a
  // non-zero row offset are pointer arithmetic on a null pointer (UBSan).
  if (r == 0) return Eigen::MatrixXd(k_ * n_, 0);
  Eigen::MatrixXd Z = Y;
  // Forward: Z_i = Y_i − E_iᵀ S_{i−1}⁻¹ Z_{i−1}.
  for (int i = 1; i < n_; ++i) {
    Z.middleRows(k_ * i, k_) -= E_[i].transpose() * S_[i - 1].solve(Z.middleRows(k_ * (i - 1), k_));
  }
  // Backward: X_i = S_i⁻¹ (Z_i − E_{i+1} X_{i+1}).
  Eigen::MatrixXd X(k_ * n_, r);
  for (int i = n_ - 1; i >= 0; --i) {
    Eigen::MatrixXd rhs = Z.middleRows(k_ * i, k_);
    if (i + 1 < n_) rhs -= E_[i + 1] * X.middleRows(k_ * (i + 1), k_);
    X.middleRows(k_ * i, k_) = S_[i].solve(rhs);
  }
  return X;
}

Eigen::MatrixXd ChainMapCovariance::ChainMarginal(int i) const {
  if (i < 0 || i >= n_) {
    throw std::invalid_argument("ChainMapCovariance::ChainMarginal: no chain block " +
                                std::to_string(i));
  }
  if (m_ == 0) return chain_inverse_[i];
  const auto Xi = X_.middleRows(k_ * i, k_);
  Eigen::MatrixXd P = chain_inverse_[i] + Xi * map_covariance_ * Xi.transpose();
  return 0.5 * (P + P.transpose());
}

Eigen::MatrixXd ChainMapCovariance::ChainMapCross(int i) const {
  if (i < 0 || i >= n_) {
    throw std::invalid_argument("ChainMapCovariance::ChainMapCross: no chain block " +
                                std::to_string(i));
  }
  if (m_ == 0) return Eigen::MatrixXd(k_, 0);
  return -X_.middleRows(k_ * i, k_) * map_covariance_;
}

Eigen::MatrixXd ChainMapCovariance::CovarianceOf(const Eigen::MatrixXd& L) const {
  const int c0 = k_ * n_;
  if (L.cols() != c0 + m_) {
    throw std::invalid_argument("ChainMapCovariance::CovarianceOf: L has " +
                                std::to_string(L.cols()) + " columns, the variables are " +
                                std::to_string(c0 + m_));
  }
  // With W = Xᵀ L_rᵀ − L_mᵀ: L Σ Lᵀ = L_r A⁻¹ L_rᵀ + Wᵀ Σ_mm W (docs/accuracy.md).
  const Eigen::MatrixXd Lr_t = L.leftCols(c0).transpose();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(L.rows(), L.rows());
  if (c0 > 0) out += L.leftCols(c0) * SolveChain(Lr_t);
  if (m_ > 0) {
    const Eigen::MatrixXd W = X_.transpose() * Lr_t - L.rightCols(m_).transpose();
    out += W.transpose() * map_covariance_ * W;
  }
  return 0.5 * (out + out.transpose());
}

}  // namespace camnet
