// The Fisher information of the recorded problem at the current estimate
// (NetworkSmoother::Information, camnet/estimation/smoother/smoother_information.h).

#include <cmath>
#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/smoother/smoother_impl.h"
#include "estimation/smoother/smoother_problem.h"

namespace camnet {

using smoother_internal::ProblemKind;
using smoother_internal::SmootherProblem;

int SmootherInformation::ChainBlockOfNode(int node) const {
  // chain_nodes is ascending and contiguous: every node but (perhaps) the first.
  if (chain_nodes.empty() || node < chain_nodes.front() || node > chain_nodes.back()) return -1;
  return node - chain_nodes.front();
}

SmootherInformation NetworkSmoother::Information() {
  Impl& s = *impl_;
  s.NodeAtCurrentTime();
  const ProblemKind kind = s.options.measurements == SmootherMeasurements::kCorners
                               ? ProblemKind::kCorners
                               : ProblemKind::kRelativePoses;
  SmootherProblem problem(s.graph, s.options, kind);

  SmootherInformation out;
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = false;  // the information of the Gaussian noise model
  evaluate.num_threads = s.options.num_threads;
  int column = 0;
  for (std::size_t n = s.graph.gauge_constant ? 1 : 0; n < s.graph.nodes.size(); ++n) {
    evaluate.parameter_blocks.push_back(s.graph.nodes[n].pose.data());
    out.chain_nodes.push_back(static_cast<int>(n));
    column += 3;
  }
  for (std::size_t c = 0; c < s.graph.cameras.size(); ++c) {
    auto& camera = s.graph.cameras[c];
    SmootherInformation::Camera columns;
    columns.cam = camera.cam;
    evaluate.parameter_blocks.push_back(camera.pose.data());
    columns.pose_column = column;
    column += 6;
    if (problem.IntrinsicsInProblem(static_cast<int>(c))) {
      double* k = camera.model.params.data();
      evaluate.parameter_blocks.push_back(k);
      columns.intrinsics_column = column;
      const ceres::Manifold* manifold = problem.problem().GetManifold(k);
      const int tangent = manifold == nullptr ? kNumIntrinsics : manifold->TangentSize();
      // The subset manifold's tangent is the free entries in order; find which by the block's
      // constant entries (a unit step along each tangent direction moves exactly one entry).
      if (manifold == nullptr) {
        columns.intrinsics_free.fill(true);
      } else {
        // Ceres writes Jacobians row-major.
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> plus_jacobian(
            kNumIntrinsics, tangent);
        manifold->PlusJacobian(k, plus_jacobian.data());
        for (int e = 0; e < kNumIntrinsics; ++e) {
          columns.intrinsics_free[e] = plus_jacobian.row(e).cwiseAbs().maxCoeff() > 0.0;
        }
      }
      column += tangent;
    }
    out.cameras.push_back(columns);
  }

  double cost = 0.0;
  ceres::CRSMatrix jacobian;
  if (!problem.problem().Evaluate(evaluate, &cost, nullptr, nullptr, &jacobian)) {
    throw std::runtime_error(
        "NetworkSmoother::Information: the problem cannot be evaluated at the current estimate "
        "(a corner behind its camera?)");
  }
  if (jacobian.num_cols != column) {
    throw std::runtime_error("NetworkSmoother::Information: the Jacobian has " +
                             std::to_string(jacobian.num_cols) + " columns, expected " +
                             std::to_string(column));
  }
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>> J(
      jacobian.num_rows, jacobian.num_cols, static_cast<int>(jacobian.values.size()),
      jacobian.rows.data(), jacobian.cols.data(), jacobian.values.data());
  const Eigen::SparseMatrix<double> Jc = J;
  out.information = Jc.transpose() * Jc;

  out.num_corner_residuals = problem.num_corner_residuals();
  out.num_pose_residuals = problem.num_pose_residuals();
  out.num_odometry_residuals = problem.num_odometry_residuals();
  if (!problem.corner_blocks().empty()) {
    ceres::Problem::EvaluateOptions corners;
    corners.apply_loss_function = false;
    corners.residual_blocks = problem.corner_blocks();
    std::vector<double> residuals;
    problem.problem().Evaluate(corners, nullptr, &residuals, nullptr, nullptr);
    double sum = 0.0;
    for (double r : residuals) sum += r * r;
    // The residuals are whitened by 1/σ: undo it to read pixels.
    out.corner_residual_rms_px =
        s.options.pixel_sigma_px * std::sqrt(sum / static_cast<double>(residuals.size()));
  }
  for (const auto& node : s.graph.nodes) out.node_times_ns.push_back(node.t_ns);
  for (const auto& step : s.graph.steps) {
    out.step_nodes.push_back(step.node);
    out.step_on_node.push_back(step.distance_m == 0.0 && step.turn_rad == 0.0);
  }
  return out;
}

}  // namespace camnet
