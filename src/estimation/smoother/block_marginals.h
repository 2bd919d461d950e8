#pragma once
// The joint marginal covariance of a chosen set S of parameter blocks of a Ceres problem, at
// its current values, from one sparse Cholesky factorization (CHOLMOD) of the Gauss-Newton
// Hessian H = JᵀJ with the blocks of S ordered last:
//
//   P H Pᵀ = L Lᵀ,  L = [L_RR 0; L_SR L_SS]  ⇒  (H⁻¹)_SS = (L_SS L_SSᵀ)⁻¹ = Zᵀ Z,  Z = L_SS⁻¹,
//
// because L_SS L_SSᵀ is the Schur complement H_SS − H_SR H_RR⁻¹ H_RS, the information of S once
// every other variable is marginalized out. Only the dense |S| x |S| corner of the factor is
// ever inverted, so asking for a few blocks costs one factorization (what a Levenberg-Marquardt
// iteration costs), not one back-substitution per column of the covariance as
// ceres::Covariance does. The rest is ordered by CAMD (constrained approximate minimum
// degree), which keeps the fill of L_RR as an unconstrained ordering would. Derivation and
// measurements: docs/smoother_network.md ("Covariances").
//
// J is the problem's own Jacobian in the blocks' tangent spaces (ceres::Problem::Evaluate), with
// the robust loss applied as in the solve, exactly what ceres::Covariance uses.

#include <string>
#include <unordered_map>
#include <vector>

#include <ceres/problem.h>

#include <Eigen/Core>

namespace camnet::smoother_internal {

class BlockMarginals {
 public:
  // Factors the problem's Hessian with `blocks` (variable blocks of `problem`, each once) last.
  // Every other non-constant block is marginalized out; with no block asked for nothing is
  // factored (and the object is empty). Returns false, with the reason in
  // *message, when a block is not a variable of the problem or H is rank deficient
  // (a reciprocal condition number of L below min_reciprocal_condition, the test
  // ceres::Covariance makes on its QR factor); the object is then empty.
  bool Compute(ceres::Problem& problem, const std::vector<const double*>& blocks,
               std::string* message, double min_reciprocal_condition = 1e-14);

  bool Empty() const { return offsets_.empty(); }
  // After a Compute that found H not positive definite: the block whose column the
  // factorization stopped at (in the elimination order, the first that depends linearly on
  // those before it), or nullptr.
  const double* FailedBlock() const { return failed_block_; }
  bool Has(const double* block) const { return offsets_.count(block) != 0; }

  // The covariance between blocks a and b of S in their tangent spaces (rows: a's tangent
  // size, columns: b's). Throws std::invalid_argument for a block not in S.
  Eigen::MatrixXd TangentBlock(const double* a, const double* b) const;
  // The joint covariance of several blocks of S, in the order given, in their tangent spaces.
  Eigen::MatrixXd TangentJoint(const std::vector<const double*>& blocks) const;

 private:
  struct Slot {
    int offset = 0;  // first column of the block in Z
    int size = 0;    // tangent size
  };
  Slot SlotOf(const double* block) const;

  std::unordered_map<const double*, Slot> offsets_;
  // Z = L_SS⁻¹ (lower triangular): block (a, b) of the covariance is Z(:, a)ᵀ Z(:, b), and since
  // Z is lower triangular only the rows from max(a, b) down contribute.
  Eigen::MatrixXd Z_;
  const double* failed_block_ = nullptr;
};

}  // namespace camnet::smoother_internal
