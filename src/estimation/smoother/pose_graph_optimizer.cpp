#include "camnet/estimation/smoother/pose_graph_optimizer.h"

#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <chrono>
#include <map>
#include <stdexcept>
#include <variant>
#include <vector>

#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/estimation/smoother/pose2_between_factor.h"
#include "camnet/estimation/smoother/pose3_between_factor.h"
#include "camnet/estimation/smoother/pose_graph_initialization.h"
#include "camnet/estimation/smoother/pose_graph_objective.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "estimation/smoother/pose_graph_indexing.h"
#include "estimation/smoother/sparse_solver_setup.h"

namespace camnet {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSinceStart(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What differs between SE(2) and SE(3): block type, manifold and factor.
struct Traits2d {
  using Graph = PoseGraph2d;
  using Block = Pose2Block;
  static constexpr int kBlockSize = kPose2BlockSize;
  static ceres::Manifold* NewManifold() { return NewPose2Manifold(); }
  static ceres::CostFunction* NewFactor(const PoseGraph2dEdge& edge,
                                        G2oInformationConvention convention) {
    return Pose2BetweenFactor::Create(
        edge.T_from_to, SqrtInformationFromInformation<3>(FactorInformation(edge, convention)));
  }
  static Pose2 FromBlock(const Block& b) { return Pose2FromBlock(b.data()); }
};

struct Traits3d {
  using Graph = PoseGraph3d;
  using Block = Pose3Block;
  static constexpr int kBlockSize = kPose3BlockSize;
  static ceres::Manifold* NewManifold() { return NewPose3Manifold(); }
  static ceres::CostFunction* NewFactor(const PoseGraph3dEdge& edge,
                                        G2oInformationConvention convention) {
    return Pose3BetweenFactor::Create(
        edge.T_from_to, SqrtInformationFromInformation<6>(FactorInformation(edge, convention)));
  }
  static Pose3 FromBlock(const Block& b) { return Pose3FromBlock(b.data()); }
};

template <typename Traits>
PoseGraphSummary Optimize(const PoseGraphOptions& options, typename Traits::Graph* graph) {
  options.Validate();
  if (graph == nullptr) throw std::invalid_argument("OptimizePoseGraph: graph is null");
  const IndexedGraph g = IndexGraph(*graph);
  CheckConnected(g);

  PoseGraphSummary summary;
  summary.num_vertices = static_cast<int>(graph->poses.size());
  summary.num_edges = static_cast<int>(graph->edges.size());
  if (graph->has_vertex_estimates) {
    summary.file_half_chi2 = HalfChi2(*graph, options.information);
    summary.file_sesync = SeSyncObjective(*graph);
  }

  const Clock::time_point init_start = Clock::now();
  switch (options.initialization) {
    case PoseGraphInitialization::kChordal:
      InitializeChordal(graph, options.information);
      break;
    case PoseGraphInitialization::kOdometry:
      InitializeOdometry(graph);
      break;
    case PoseGraphInitialization::kFile:
      if (!graph->has_vertex_estimates) {
        throw std::invalid_argument(
            "pose graph initialization 'file' needs VERTEX lines, and this graph has none");
      }
      break;
  }
  summary.initialization_seconds = SecondsSinceStart(init_start);
  summary.initial_half_chi2 = HalfChi2(*graph, options.information);
  summary.initial_sesync = SeSyncObjective(*graph);

  // Blocks live in a map keyed by vertex id, so their addresses are stable and in id order.
  std::map<int, typename Traits::Block> blocks;
  for (const auto& [id, pose] : graph->poses) blocks[id] = ToBlock(pose);

  ceres::Problem problem;  // owns the cost functions and the (shared) manifold
  ceres::Manifold* manifold = Traits::NewManifold();
  std::vector<double*> order;
  for (auto& [id, block] : blocks) {
    problem.AddParameterBlock(block.data(), Traits::kBlockSize, manifold);
    order.push_back(block.data());
  }
  for (const auto& edge : graph->edges) {
    problem.AddResidualBlock(Traits::NewFactor(edge, options.information), nullptr,
                             blocks.at(edge.from).data(), blocks.at(edge.to).data());
  }
  // The gauge: FIX vertices if the file names any, else the anchor.
  if (graph->fixed.empty()) {
    problem.SetParameterBlockConstant(blocks.at(g.ids[g.anchor]).data());
    summary.num_fixed = 1;
  } else {
    for (int id : graph->fixed) {
      const auto it = blocks.find(id);
      if (it == blocks.end()) {
        throw std::invalid_argument("pose graph: fixed vertex " + std::to_string(id) +
                                    " is not in the graph");
      }
      problem.SetParameterBlockConstant(it->second.data());
    }
    summary.num_fixed = static_cast<int>(graph->fixed.size());
  }

  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.minimizer_progress_to_stdout = options.log_progress;
  solver_options.logging_type =
      options.log_progress ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  ApplySparseSolverOptions(options.solver, order, &solver_options);

  ceres::Solver::Summary ceres_summary;
  const Clock::time_point solve_start = Clock::now();
  ceres::Solve(solver_options, &problem, &ceres_summary);
  summary.solve_seconds = SecondsSinceStart(solve_start);
  summary.linear_solver_seconds = ceres_summary.linear_solver_time_in_seconds;
  summary.evaluation_seconds = ceres_summary.residual_evaluation_time_in_seconds +
                               ceres_summary.jacobian_evaluation_time_in_seconds;
  if (!ceres_summary.IsSolutionUsable()) {
    throw std::runtime_error("pose graph optimization failed: " + ceres_summary.message);
  }
  summary.iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.termination = ceres_summary.message;

  for (const auto& [id, block] : blocks) graph->poses[id] = Traits::FromBlock(block);
  summary.final_half_chi2 = HalfChi2(*graph, options.information);
  summary.final_sesync = SeSyncObjective(*graph);
  return summary;
}

}  // namespace

PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph2d* graph) {
  return Optimize<Traits2d>(options, graph);
}

PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph3d* graph) {
  return Optimize<Traits3d>(options, graph);
}

PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph* graph) {
  if (graph == nullptr) throw std::invalid_argument("OptimizePoseGraph: graph is null");
  return std::visit([&options](auto& g) { return OptimizePoseGraph(options, &g); }, *graph);
}

}  // namespace camnet
