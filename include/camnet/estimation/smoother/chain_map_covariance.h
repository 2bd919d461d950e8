#pragma once
// Selected blocks of the inverse of an information matrix with the structure of every
// camera-network problem: a chain of robot poses first, then a small dense "map" part (camera
// poses and intrinsics),
//
//   Λ = [[A, B], [Bᵀ, C]],   A block tridiagonal (n blocks of k x k: robot pose i couples
//                            only with i - 1 and i + 1, through odometry), C dense (m x m).
//
// The robot poses are eliminated by the block-tridiagonal recursion (forward Schur complements
// S_i = D_i − E_iᵀ S_{i−1}⁻¹ E_i, E_i = A(i−1, i)), which leaves the map's covariance as the
// inverse of the m x m Schur complement C − Bᵀ A⁻¹ B, and each robot marginal as
// (A⁻¹)_ii + X_i Σ_mm X_iᵀ with X = A⁻¹ B. The diagonal blocks of A⁻¹ come from the backward
// pass (A⁻¹)_ii = S_i⁻¹ + G_i (A⁻¹)_{i+1,i+1} G_iᵀ, G_i = S_i⁻¹ E_{i+1}. Everything is O(n m²):
// the (kn + m)² inverse is never formed. Derivation: docs/accuracy.md.

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace camnet {

class ChainMapCovariance {
 public:
  // `information` is symmetric (both triangles stored) of size block_size * num_blocks + m.
  // Throws std::invalid_argument when the sizes do not fit or an entry of the chain part lies
  // outside the block-tridiagonal band; std::runtime_error when Λ is not positive definite
  // (the message names the chain block, or the map column, where the factorization failed).
  ChainMapCovariance(const Eigen::SparseMatrix<double>& information, int block_size,
                     int num_blocks);

  int BlockSize() const { return k_; }
  int NumBlocks() const { return n_; }
  int ChainSize() const { return k_ * n_; }
  int MapSize() const { return m_; }

  // The map part's covariance Σ_mm (m x m).
  const Eigen::MatrixXd& MapCovariance() const { return map_covariance_; }
  // Chain block i's marginal covariance (k x k), and its cross covariance with the map (k x m).
  Eigen::MatrixXd ChainMarginal(int i) const;
  Eigen::MatrixXd ChainMapCross(int i) const;
  // L Σ Lᵀ for any r x (kn + m) matrix L: the covariance of r linear functions of the
  // variables, from r solves (O(n r (k + m))).
  Eigen::MatrixXd CovarianceOf(const Eigen::MatrixXd& L) const;

 private:
  // A⁻¹ Y for a (kn) x r matrix Y.
  Eigen::MatrixXd SolveChain(const Eigen::MatrixXd& Y) const;

  int k_ = 0, n_ = 0, m_ = 0;
  std::vector<Eigen::MatrixXd> D_;              // diagonal blocks of A
  std::vector<Eigen::MatrixXd> E_;              // E_[i] = A(i−1, i) for i >= 1 (E_[0] unused)
  std::vector<Eigen::LLT<Eigen::MatrixXd>> S_;  // forward Schur complements, factored
  std::vector<Eigen::MatrixXd> chain_inverse_;  // (A⁻¹)_ii
  Eigen::MatrixXd X_;                           // A⁻¹ B (kn x m)
  Eigen::MatrixXd map_covariance_;              // (C − Bᵀ A⁻¹ B)⁻¹
};

}  // namespace camnet
