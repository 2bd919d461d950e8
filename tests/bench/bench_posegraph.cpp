// Solve time of the pose-graph optimizer (Levenberg-Marquardt + SPARSE_NORMAL_CHOLESKY), per
// sparse backend and fill-reducing ordering, on the public benchmarks when ../shared/data is
// present and on synthetic graphs of growing size. Every run starts from the same chordal
// initialization, computed once outside the timing, so the time is Levenberg-Marquardt's (plus
// three O(edges) objective evaluations). Read the CPU column (process CPU time): on a shared
// machine the wall time mostly measures the other processes.
//
//   build/<dir>/bench/bench_posegraph
//
// Arguments: /<graph>/<backend>/<ordering> with graph 0 = intel, 1 = parking-garage,
// 2..4 = synthetic SE(2) grid walks of 1000, 4000, 16000 poses, 5..6 = synthetic SE(3)
// helices of 1000, 4000 poses; backend 0 = SuiteSparse, 1 = Eigen; ordering 0 = block AMD,
// 1 = CHOLMOD postordered, 2 = natural. Table and reading: docs/smoother.md.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>
#include <variant>

#include "camnet/estimation/smoother/pose_graph_initialization.h"
#include "camnet/estimation/smoother/pose_graph_optimizer.h"
#include "camnet/io/g2o.h"
#include "estimation/posegraph_test_util.h"
#include "test_support.h"

namespace camnet {
namespace {

const char* kGraphNames[] = {"intel",        "parking-garage", "grid2d-1000", "grid2d-4000",
                             "grid2d-16000", "helix3d-1000",   "helix3d-4000"};

Mat3 GridCovariance() {
  Mat3 c;
  c << 4e-4, 1e-4, 2e-5,  //
      1e-4, 2e-4, -1e-5,  //
      2e-5, -1e-5, 1e-4;
  return c;
}

// The graph, chordally initialized; nullptr when its data is absent.
const PoseGraph* Graph(int index) {
  static std::map<int, std::unique_ptr<PoseGraph>> cache;
  auto it = cache.find(index);
  if (it != cache.end()) return it->second.get();
  std::unique_ptr<PoseGraph> graph;
  const std::filesystem::path data = testing::SharedDataDir() / "posegraph";
  std::mt19937_64 rng(index);
  switch (index) {
    case 0:
    case 1: {
      const std::filesystem::path file = data / (std::string(kGraphNames[index]) + ".g2o");
      if (testing::SharedDataDir().empty() || !std::filesystem::exists(file)) break;
      graph = std::make_unique<PoseGraph>(ReadG2o(file));
      break;
    }
    case 2:
    case 3:
    case 4: {
      const int n = index == 2 ? 1000 : (index == 3 ? 4000 : 16000);
      graph = std::make_unique<PoseGraph>(testing::MakeSynthetic2d(n, GridCovariance(), rng).noisy);
      break;
    }
    default: {
      const int n = index == 5 ? 1000 : 4000;
      graph = std::make_unique<PoseGraph>(
          testing::MakeSynthetic3d(n, Mat6::Identity() * 2e-4, rng).noisy);
      break;
    }
  }
  if (graph) {
    std::visit([](auto& g) { InitializeChordal(&g, G2oInformationConvention::kAsGiven); }, *graph);
  }
  return cache.emplace(index, std::move(graph)).first->second.get();
}

void BM_PoseGraphSolve(benchmark::State& state) {
  const int index = static_cast<int>(state.range(0));
  const PoseGraph* graph = Graph(index);
  if (graph == nullptr) {
    state.SkipWithError("data/posegraph not found");
    return;
  }
  PoseGraphOptions options;
  options.initialization = PoseGraphInitialization::kFile;
  options.solver.backend =
      state.range(1) == 0 ? SparseBackend::kSuiteSparse : SparseBackend::kEigenSparse;
  options.solver.ordering = static_cast<SparseOrdering>(state.range(2));
  PoseGraphSummary summary;
  for (auto _ : state) {
    state.PauseTiming();
    PoseGraph copy = *graph;
    state.ResumeTiming();
    summary = OptimizePoseGraph(options, &copy);
  }
  state.SetLabel(std::string(kGraphNames[index]) + " " + ToString(options.solver.backend) + " " +
                 ToString(options.solver.ordering));
  state.counters["vertices"] = summary.num_vertices;
  state.counters["edges"] = summary.num_edges;
  state.counters["iterations"] = summary.iterations;
  state.counters["final_half_chi2"] = summary.final_half_chi2;
  // Share of Ceres' (wall) solve time spent factorizing; the rest is mostly autodiff.
  state.counters["linear_fraction"] = summary.linear_solver_seconds / summary.solve_seconds;
}

void Arguments(benchmark::internal::Benchmark* b) {
  for (int graph = 0; graph < 7; ++graph) {
    b->Args({graph, 0, 0});  // SuiteSparse, block AMD
    b->Args({graph, 0, 1});  // SuiteSparse, CHOLMOD postordered
    b->Args({graph, 1, 0});  // Eigen, block AMD
    // Natural (id) order fills in with every loop closure: seconds already on intel, so only
    // the two smallest graphs show it.
    if (graph == 0 || graph == 2) b->Args({graph, 0, 2});
  }
}

BENCHMARK(BM_PoseGraphSolve)
    ->Apply(Arguments)
    ->MeasureProcessCPUTime()
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace camnet
