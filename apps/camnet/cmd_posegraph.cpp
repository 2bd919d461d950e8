// `camnet posegraph`: optimize an SE(2)/SE(3) pose graph from a g2o file with the smoother's
// factors, write the result as g2o, and print the objectives that the benchmarks are scored by.

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "camnet/commands.h"
#include "camnet/core/limits.h"
#include "camnet/estimation/smoother/pose_graph_optimizer.h"
#include "camnet/estimation/smoother/pose_graph_options.h"
#include "camnet/estimation/smoother/sparse_solver_options.h"
#include "camnet/io/g2o.h"
#include "camnet/io/output_guard.h"

namespace camnet::cli {
namespace {

struct PosegraphArgs {
  std::string g2o;
  std::string out;
  std::string init = "chordal";
  std::string information = "as_given";
  std::string backend = "suite_sparse";
  std::string ordering = "block_amd";
  int max_iterations = 200;
  int threads = 1;
  bool progress = false;
  bool repair_information = false;
};

// What --repair-information changed: how many matrices, and by how much (Frobenius norm of the
// change, absolute and relative to the file's matrix), the largest with its line.
void PrintRepairs(const std::vector<G2oInformationRepair>& repairs) {
  if (repairs.empty()) {
    std::printf("information repair: every information matrix was positive definite\n");
    return;
  }
  const G2oInformationRepair* worst = &repairs.front();
  for (const G2oInformationRepair& r : repairs) {
    if (r.relative_change > worst->relative_change) worst = &r;
  }
  std::printf(
      "information repair: %zu matrices not positive definite replaced by the nearest "
      "positive-definite ones; largest change on line %d: |dI|_F = %.6g (%.3g of |I|_F, "
      "smallest eigenvalue was %.6g)\n",
      repairs.size(), worst->line, worst->frobenius_change, worst->relative_change,
      worst->min_eigenvalue);
}

void PrintSummary(const PoseGraphSummary& s, const PoseGraphOptions& options, bool three_d) {
  const auto line = [](const char* what, double half_chi2, double sesync) {
    std::printf("  %-16s 1/2 chi2 = %-14.6g SE-Sync f = %.6g\n", what, half_chi2, sesync);
  };
  std::printf("pose graph: %s, %d vertices, %d edges, %d fixed\n", three_d ? "SE(3)" : "SE(2)",
              s.num_vertices, s.num_edges, s.num_fixed);
  std::printf(
      "information: %s; initialization: %s (%.3f s); solver: SPARSE_NORMAL_CHOLESKY %s, "
      "%s ordering\n",
      ToString(options.information).c_str(), ToString(options.initialization).c_str(),
      s.initialization_seconds, ToString(options.solver.backend).c_str(),
      ToString(options.solver.ordering).c_str());
  if (!std::isnan(s.file_half_chi2)) line("file estimate", s.file_half_chi2, s.file_sesync);
  line("initial", s.initial_half_chi2, s.initial_sesync);
  line("final", s.final_half_chi2, s.final_sesync);
  std::printf("iterations: %d, solve time: %.3f s (linear solver %.3f s, evaluation %.3f s)\n",
              s.iterations, s.solve_seconds, s.linear_solver_seconds, s.evaluation_seconds);
  std::printf("%s\n", s.termination.c_str());
}

}  // namespace

void AddPosegraphCommand(CLI::App& app) {
  auto args = std::make_shared<PosegraphArgs>();
  auto* cmd = app.add_subcommand(
      "posegraph", "Optimize an SE(2)/SE(3) pose graph (g2o file) and write the result as g2o");
  cmd->add_option("--g2o", args->g2o, "Input pose graph (VERTEX_SE2/EDGE_SE2 or SE3:QUAT)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output g2o file with the optimized vertices")->required();
  cmd->add_option("--init", args->init, "Initialization: chordal, odometry or file")
      ->check(CLI::IsMember({"chordal", "odometry", "file"}))
      ->capture_default_str();
  cmd->add_option("--information", args->information,
                  "How edge information weights the error: as_given (Ceres examples, SE-Sync) "
                  "or g2o (g2o's own error: SE(3) rotation information halved)")
      ->check(CLI::IsMember({"as_given", "g2o"}))
      ->capture_default_str();
  cmd->add_option("--sparse", args->backend, "Sparse Cholesky: suite_sparse or eigen_sparse")
      ->check(CLI::IsMember({"suite_sparse", "eigen_sparse"}))
      ->capture_default_str();
  cmd->add_option("--ordering", args->ordering,
                  "Fill-reducing ordering: block_amd, cholmod_postordered or natural")
      ->check(CLI::IsMember({"block_amd", "cholmod_postordered", "natural"}))
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "Levenberg-Marquardt iterations")
      ->check(CLI::Range(1, limits::kMaxIterations))
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads for Jacobian evaluation")
      ->check(CLI::Range(1, limits::kMaxThreads))
      ->capture_default_str();
  cmd->add_flag("--progress", args->progress, "Print Ceres' per-iteration progress");
  cmd->add_flag("--repair-information", args->repair_information,
                "Replace each information matrix that is not positive definite by the nearest "
                "one with eigenvalues >= 1e-6 x its largest (eigenvalue clipping, Higham 1988) "
                "and report them; without it such a file is refused");

  cmd->callback([args] {
    PoseGraphOptions options;
    options.initialization = ParsePoseGraphInitialization(args->init);
    options.information = ParseG2oInformationConvention(args->information);
    options.solver.backend = ParseSparseBackend(args->backend);
    options.solver.ordering = ParseSparseOrdering(args->ordering);
    options.solver.num_threads = args->threads;
    options.max_iterations = args->max_iterations;
    options.log_progress = args->progress;
    options.Validate();
    CheckOutputPath(args->out, "--out", {{args->g2o, "--g2o"}});
    CheckOutputFolderExists(args->out, "--out");

    spdlog::info("reading {}", args->g2o);
    G2oReadOptions read_options;
    read_options.repair_information = args->repair_information;
    std::vector<G2oInformationRepair> repairs;
    PoseGraph graph = ReadG2o(args->g2o, read_options, &repairs);
    if (args->repair_information) PrintRepairs(repairs);
    const PoseGraphSummary summary = OptimizePoseGraph(options, &graph);
    PrintSummary(summary, options, std::holds_alternative<PoseGraph3d>(graph));
    WriteG2o(graph, std::filesystem::path(args->out));
    std::printf("wrote %s\n", args->out.c_str());
    // A solve that stopped at the iteration limit is still a usable (improved) graph.
    if (!summary.converged) spdlog::warn("the solver did not converge: {}", summary.termination);
    SetExitCode(0);
  });
}

}  // namespace camnet::cli
