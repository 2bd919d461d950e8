#include "estimation/smoother/block_marginals.h"

#include <camd.h>
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <cholmod.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <unordered_set>

namespace camnet::smoother_internal {
namespace {

// CHOLMOD's workspace, released on every path out.
class Cholmod {
 public:
  Cholmod() {
    cholmod_start(&common_);
    common_.print = 0;  // failures are reported through the return value, not on stderr
  }
  ~Cholmod() {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
  cholmod_common* common() { return &common_; }
  cholmod_factor*& factor() { return factor_; }

 private:
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
};

}  // namespace

bool BlockMarginals::Compute(ceres::Problem& problem, const std::vector<const double*>& blocks,
                             std::string* message, double min_reciprocal_condition) {
  offsets_.clear();
  Z_.resize(0, 0);
  failed_block_ = nullptr;

  // --- The variable blocks: R (everything else) first, then S in the order given. ---
  std::vector<double*> all;
  problem.GetParameterBlocks(&all);
  std::unordered_map<const double*, int> index;  // block -> variable index
  std::vector<const double*> variables;
  std::vector<int> tangent;
  auto add_variable = [&](const double* b) {
    index.emplace(b, static_cast<int>(variables.size()));
    variables.push_back(b);
    tangent.push_back(problem.ParameterBlockTangentSize(b));
  };
  std::unordered_set<const double*> in_s;
  for (const double* b : blocks) {
    if (!problem.HasParameterBlock(b) || problem.IsParameterBlockConstant(const_cast<double*>(b))) {
      *message = "a block asked for is not a variable of the problem";
      return false;
    }
    if (!in_s.insert(b).second) {
      *message = "a block is asked for twice";
      return false;
    }
  }
  // R in the order the residual blocks first touch them (the order they were added), not in
  // GetParameterBlocks' order, which is by address: CAMD breaks ties by the input order, and the
  // sums of the factorization follow the ordering, so an address order would make the last bits
  // of the covariances (1e-8 of them, through the Hessian's condition) depend on the heap, and a
  // live run differ from the replay of its recording (docs/online.md). A variable no residual
  // touches (H singular: the factorization fails below) comes last.
  auto consider = [&](double* b) {
    if (index.count(b) == 0 && in_s.count(b) == 0 && !problem.IsParameterBlockConstant(b)) {
      add_variable(b);
    }
  };
  std::vector<ceres::ResidualBlockId> residuals;
  problem.GetResidualBlocks(&residuals);  // program order
  std::vector<double*> parameters;
  for (ceres::ResidualBlockId id : residuals) {
    problem.GetParameterBlocksForResidualBlock(id, &parameters);
    for (double* b : parameters) consider(b);
  }
  for (double* b : all) consider(b);
  // Nothing asked for: nothing to factor (also when nothing is a variable at all).
  if (blocks.empty()) return true;
  const int num_rest = static_cast<int>(variables.size());
  for (const double* b : blocks) add_variable(b);
  const int nb = static_cast<int>(variables.size());

  // --- Which variables each residual block touches, and the block pattern of H. ---
  std::vector<int> touched;           // variable indices, residual by residual
  std::vector<int> touched_start{0};  // residual r's are touched[touched_start[r] ...]
  std::vector<std::vector<int>> neighbours(nb);
  for (ceres::ResidualBlockId id : residuals) {
    problem.GetParameterBlocksForResidualBlock(id, &parameters);
    const std::size_t first = touched.size();
    for (const double* b : parameters) {
      const auto it = index.find(b);
      touched.push_back(it == index.end() ? -1 : it->second);
    }
    for (std::size_t a = first; a < touched.size(); ++a) {
      for (std::size_t b = first; b < touched.size(); ++b) {
        if (a != b && touched[a] >= 0 && touched[b] >= 0) {
          neighbours[touched[a]].push_back(touched[b]);
        }
      }
    }
    touched_start.push_back(static_cast<int>(touched.size()));
  }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  // --- Block ordering: CAMD with S as the last constraint set. ---
  std::vector<int> Ap{0}, Ai;
  for (const auto& list : neighbours) {
    Ai.insert(Ai.end(), list.begin(), list.end());
    Ap.push_back(static_cast<int>(Ai.size()));
  }
  std::vector<int> constraint(nb, 0), order(nb);
  std::fill(constraint.begin() + num_rest, constraint.end(), 1);
  const int status =
      camd_order(nb, Ap.data(), Ai.data(), order.data(), nullptr, nullptr, constraint.data());
  if (status != CAMD_OK && status != CAMD_OK_BUT_JUMBLED) {
    *message = "CAMD ordering failed";
    return false;
  }
  std::vector<int> position(nb);  // variable -> position in the elimination order
  for (int k = 0; k < nb; ++k) position[order[k]] = k;
  for (int v = num_rest; v < nb; ++v) {
    if (position[v] < num_rest) {
      *message = "the ordering did not keep the asked-for blocks last";
      return false;
    }
  }
  // Scalar offsets in the elimination order.
  std::vector<int> start(nb + 1, 0);
  for (int k = 0; k < nb; ++k) start[k + 1] = start[k] + tangent[order[k]];
  const int n = start[nb];

  // --- The lower triangle of P H Pᵀ, block column by block column: each scalar column of block
  // column k holds the whole diagonal block (CHOLMOD ignores the upper part) and then every
  // block below it, so a block's rows sit at the same offset in each of its columns. ---
  std::vector<std::vector<int>> rows_below(nb);  // positions > k coupled to k
  for (int v = 0; v < nb; ++v) {
    for (int w : neighbours[v]) {
      if (position[w] > position[v]) rows_below[position[v]].push_back(position[w]);
    }
  }
  std::vector<std::vector<int>> row_offset(nb);  // offset of each row block in a column of k
  std::vector<int> column_height(nb);
  for (int k = 0; k < nb; ++k) {
    std::sort(rows_below[k].begin(), rows_below[k].end());
    int height = tangent[order[k]];
    for (int r : rows_below[k]) {
      row_offset[k].push_back(height);
      height += tangent[order[r]];
    }
    column_height[k] = height;
  }
  std::vector<int> Hp(n + 1, 0);
  for (int k = 0; k < nb; ++k) {
    for (int c = start[k]; c < start[k + 1]; ++c) Hp[c + 1] = Hp[c] + column_height[k];
  }
  std::vector<int> Hi(Hp[n]);
  std::vector<double> Hx(Hp[n], 0.0);
  for (int k = 0; k < nb; ++k) {
    for (int c = start[k]; c < start[k + 1]; ++c) {
      int p = Hp[c];
      for (int r = start[k]; r < start[k + 1]; ++r) Hi[p++] = r;
      for (int b : rows_below[k]) {
        for (int r = start[b]; r < start[b + 1]; ++r) Hi[p++] = r;
      }
    }
  }
  // Where block (row position i >= column position k) starts in each column of k.
  auto offset_in_column = [&](int i, int k) {
    if (i == k) return 0;
    const auto it = std::lower_bound(rows_below[k].begin(), rows_below[k].end(), i);
    return row_offset[k][it - rows_below[k].begin()];
  };

  // --- Accumulate JᵀJ residual block by residual block: tangent Jacobians with the robust
  // loss applied as the solve and ceres::Covariance apply it (Ceres' Corrector: Triggs et al.,
  // "Bundle adjustment: a modern synthesis", 4.3). The cost functions are called directly and
  // each manifold's PlusJacobian is taken once per block, not once per residual. ---
  std::vector<int> ambient(nb);
  std::vector<std::vector<double>> plus_jacobian(nb);  // ambient x tangent, row-major; empty: I
  for (int v = 0; v < nb; ++v) {
    ambient[v] = problem.ParameterBlockSize(variables[v]);
    const ceres::Manifold* manifold = problem.GetManifold(variables[v]);
    if (manifold == nullptr) continue;
    plus_jacobian[v].resize(static_cast<std::size_t>(ambient[v]) * tangent[v]);
    if (!manifold->PlusJacobian(variables[v], plus_jacobian[v].data())) {
      *message = "a manifold's PlusJacobian failed";
      return false;
    }
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<std::vector<double>> ambient_storage, tangent_storage;
  std::vector<double*> ambient_jacobians;
  std::vector<double> residual_values;
  for (std::size_t r = 0; r < residuals.size(); ++r) {
    problem.GetParameterBlocksForResidualBlock(residuals[r], &parameters);
    const ceres::CostFunction& cost = *problem.GetCostFunctionForResidualBlock(residuals[r]);
    const ceres::LossFunction* loss = problem.GetLossFunctionForResidualBlock(residuals[r]);
    const int m = cost.num_residuals();
    const int* vars = touched.data() + touched_start[r];
    const int count = touched_start[r + 1] - touched_start[r];
    if (static_cast<int>(ambient_storage.size()) < count) {
      ambient_storage.resize(count);
      tangent_storage.resize(count);
    }
    ambient_jacobians.assign(count, nullptr);
    for (int a = 0; a < count; ++a) {
      if (vars[a] < 0) continue;
      ambient_storage[a].resize(static_cast<std::size_t>(m) * ambient[vars[a]]);
      ambient_jacobians[a] = ambient_storage[a].data();
    }
    residual_values.resize(m);
    if (!cost.Evaluate(parameters.data(), residual_values.data(), ambient_jacobians.data())) {
      *message = "a residual block could not be evaluated";
      return false;
    }
    // Robust loss: J <- sqrt(ρ') (I - α r rᵀ / |r|²) J, the Jacobian the solver uses.
    double sqrt_rho1 = 1.0, alpha_sq_norm = 0.0;
    if (loss != nullptr) {
      double sq_norm = 0.0;
      for (int k = 0; k < m; ++k) sq_norm += residual_values[k] * residual_values[k];
      double rho[3];
      loss->Evaluate(sq_norm, rho);
      sqrt_rho1 = std::sqrt(rho[1]);
      if (sq_norm != 0.0 && rho[2] > 0.0) {
        const double alpha = 1.0 - std::sqrt(1.0 + 2.0 * sq_norm * rho[2] / rho[1]);
        alpha_sq_norm = alpha / sq_norm;
      }
    }
    for (int a = 0; a < count; ++a) {
      if (vars[a] < 0) continue;
      const int v = vars[a];
      tangent_storage[a].resize(static_cast<std::size_t>(m) * tangent[v]);
      Eigen::Map<RowMajor> J(tangent_storage[a].data(), m, tangent[v]);
      const Eigen::Map<const RowMajor> J_ambient(ambient_jacobians[a], m, ambient[v]);
      if (plus_jacobian[v].empty()) {
        J = J_ambient;
      } else {
        J.noalias() =
            J_ambient * Eigen::Map<const RowMajor>(plus_jacobian[v].data(), ambient[v], tangent[v]);
      }
      if (alpha_sq_norm != 0.0) {
        const Eigen::Map<const Eigen::VectorXd> res(residual_values.data(), m);
        const Eigen::RowVectorXd rtj = res.transpose() * J;
        J -= alpha_sq_norm * res * rtj;
      }
      if (sqrt_rho1 != 1.0) J *= sqrt_rho1;
    }
    for (int a = 0; a < count; ++a) {
      if (vars[a] < 0) continue;
      for (int b = 0; b < count; ++b) {
        if (vars[b] < 0) continue;
        const int pa = position[vars[a]], pb = position[vars[b]];
        if (pa < pb) continue;  // the lower triangle: row block pa, column block pb
        const int ta = tangent[vars[a]], tb = tangent[vars[b]];
        const double* Ja = tangent_storage[a].data();
        const double* Jb = tangent_storage[b].data();
        const int offset = offset_in_column(pa, pb);
        for (int col = 0; col < tb; ++col) {
          double* column = Hx.data() + Hp[start[pb] + col] + offset;
          for (int row = 0; row < ta; ++row) {
            double sum = 0.0;
            for (int k = 0; k < m; ++k) sum += Ja[k * ta + row] * Jb[k * tb + col];
            column[row] += sum;
          }
        }
      }
    }
  }

  Cholmod cholmod;
  cholmod_common* c = cholmod.common();
  cholmod_sparse H{};
  H.nrow = static_cast<std::size_t>(n);
  H.ncol = static_cast<std::size_t>(n);
  H.nzmax = Hx.size();
  H.p = Hp.data();
  H.i = Hi.data();
  H.x = Hx.data();
  H.stype = -1;  // symmetric, lower triangle used
  H.itype = CHOLMOD_INT;
  H.xtype = CHOLMOD_REAL;
  H.dtype = CHOLMOD_DOUBLE;
  H.sorted = 1;
  H.packed = 1;
  // The matrix is already in elimination order.
  c->nmethods = 1;
  c->method[0].ordering = CHOLMOD_NATURAL;
  c->postorder = 0;
  cholmod_factor*& L = cholmod.factor();
  L = cholmod_analyze(&H, c);
  if (L == nullptr) {
    *message = "CHOLMOD analysis failed";
    return false;
  }
  if (!cholmod_factorize(&H, L, c) || c->status == CHOLMOD_NOT_POSDEF || L->minor < L->n) {
    *message = "the Hessian is not positive definite (rank-deficient Jacobian?)";
    // The scalar column the factorization stopped at lies in one block: name it to the caller.
    const int minor = static_cast<int>(L->minor);
    if (minor < n) {
      const int k =
          static_cast<int>(std::upper_bound(start.begin(), start.end(), minor) - start.begin()) - 1;
      failed_block_ = variables[order[k]];
    }
    return false;
  }
  // (min diag / max diag)² of L: the square of the reciprocal condition ceres::Covariance
  // bounds on R of the QR factorization (R = Lᵀ up to signs and the ordering).
  const double rcond = cholmod_rcond(L, c);
  if (!(std::sqrt(rcond) >= min_reciprocal_condition)) {
    *message = "the Hessian is rank deficient (reciprocal condition " +
               std::to_string(std::sqrt(rcond)) + ")";
    return false;
  }
  // The factor as simplicial LLᵀ, whose last columns hold L_SS.
  if (!cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, L, c)) {
    *message = "CHOLMOD could not convert the factor";
    return false;
  }
  const int first_s = start[num_rest];
  const int s_size = n - first_s;
  Eigen::MatrixXd L_ss = Eigen::MatrixXd::Zero(s_size, s_size);
  const int* Lp = static_cast<const int*>(L->p);
  const int* Li = static_cast<const int*>(L->i);
  const double* Lx = static_cast<const double*>(L->x);
  for (int j = first_s; j < n; ++j) {
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) L_ss(Li[p] - first_s, j - first_s) = Lx[p];
  }
  // Z = L_SS⁻¹ with its rows in elimination order (Σ = ZᵀZ sums over them) and its columns
  // where each block of S sits in it.
  Z_ = L_ss.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(s_size, s_size));
  for (int v = num_rest; v < nb; ++v) {
    offsets_[variables[v]] = Slot{start[position[v]] - first_s, tangent[v]};
  }
  return true;
}

BlockMarginals::Slot BlockMarginals::SlotOf(const double* block) const {
  const auto it = offsets_.find(block);
  if (it == offsets_.end()) {
    throw std::invalid_argument("BlockMarginals: the block was not among those factored last");
  }
  return it->second;
}

Eigen::MatrixXd BlockMarginals::TangentBlock(const double* a, const double* b) const {
  const Slot sa = SlotOf(a), sb = SlotOf(b);
  return Z_.middleCols(sa.offset, sa.size).transpose() * Z_.middleCols(sb.offset, sb.size);
}

Eigen::MatrixXd BlockMarginals::TangentJoint(const std::vector<const double*>& blocks) const {
  std::vector<Slot> slots;
  int size = 0;
  for (const double* b : blocks) {
    slots.push_back(SlotOf(b));
    size += slots.back().size;
  }
  Eigen::MatrixXd Zs(Z_.rows(), size);
  int offset = 0;
  for (const Slot& slot : slots) {
    Zs.middleCols(offset, slot.size) = Z_.middleCols(slot.offset, slot.size);
    offset += slot.size;
  }
  return Zs.transpose() * Zs;
}

}  // namespace camnet::smoother_internal
