// Solve and covariance time of the camera-network smoother vs trajectory length (360 m -> 5 km),
// camera count (7 -> 100) and linear solver (SuiteSparse sparse Cholesky, sparse Schur, Eigen's
// sparse Cholesky), on the synthetic office-like network of the smoother tests: a rectangular
// loop 12 x 8 m per 7 cameras (the perimeter grows with the camera count), 10 cm steps, at most
// 10 images per camera pass, 0.3 px corners, default odometry noise.
//
// The timed region is Solve() alone (Levenberg-Marquardt, warm start included, plus the
// marginal covariances); building the scene and recording it are not timed. Counters:
// solve_s and covariance_s split the (wall) time, cpu_s is the thread's CPU time of the whole
// Solve() (what counts on a shared machine: Solve runs on one thread), poses / corners /
// iterations give the size; main_iterations and *_s_per_iteration the main (corner or pose)
// stage's Levenberg-Marquardt iterations and its (wall) time per iteration, total, in residual
// and Jacobian evaluation and in the linear solver.
//
//   build/<dir>/bench/bench_smoother --benchmark_filter=Length
// Tables and the discussion: docs/smoother_network.md.

#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <tuple>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::FeedScene;
using smoother_testing::MakeScene;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One scene per (length, cameras), built once: generating 5 km of detections takes seconds.
const Scene& CachedScene(int length_m, int cameras) {
  static std::map<std::pair<int, int>, std::unique_ptr<Scene>> cache;
  auto& slot = cache[{length_m, cameras}];
  if (!slot) {
    SceneOptions o;
    const double perimeter = 40.0 * std::max(1.0, cameras / 7.0);
    o.width_m = 0.3 * perimeter;
    o.height_m = 0.2 * perimeter;
    o.num_cameras = cameras;
    // length 0: three laps, whatever the perimeter (the camera-count sweep).
    o.laps = length_m == 0 ? 3 : std::max(1, static_cast<int>(std::lround(length_m / perimeter)));
    o.max_images_per_pass = 10;
    o.seed = 7;
    slot = std::make_unique<Scene>(MakeScene(o));
  }
  return *slot;
}

// args: length (m), cameras, measurements (0 corners, 1 poses), solver (SmootherLinearSolver)
void BM_Smoother(benchmark::State& state) {
  const Scene& scene =
      CachedScene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  SmootherOptions options;
  options.measurements =
      state.range(2) == 0 ? SmootherMeasurements::kCorners : SmootherMeasurements::kRelativePoses;
  options.linear_solver = static_cast<SmootherLinearSolver>(state.range(3));
  options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  SmootherSummary summary;
  double solve = 0.0, covariance = 0.0, cpu = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
    FeedScene(scene, smoother);
    state.ResumeTiming();
    const double cpu_start = ThreadCpuSeconds();
    summary = smoother.Solve();
    cpu += ThreadCpuSeconds() - cpu_start;
    solve += summary.solve_seconds;
    covariance += summary.covariance_seconds;
    if (!summary.usable || !summary.covariance_ok) state.SkipWithError(summary.message.c_str());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["solve_s"] = solve / n;
  state.counters["covariance_s"] = covariance / n;
  state.counters["cpu_s"] = cpu / n;
  state.counters["poses"] = summary.num_robot_poses;
  state.counters["corners"] = summary.num_corner_residuals;
  state.counters["pose_factors"] = summary.num_pose_residuals;
  state.counters["iterations"] = summary.iterations;
#ifndef CAMNET_BENCH_BASELINE  // (apps/scripts/bench_baseline.sh: a commit without these)
  // The main (corner or pose) stage: iterations and seconds per iteration.
  state.counters["main_iterations"] = summary.main_iterations;
  state.counters["s_per_iteration"] = summary.main_seconds / summary.main_iterations;
  state.counters["eval_s_per_iteration"] =
      summary.main_evaluation_seconds / summary.main_iterations;
  state.counters["linear_s_per_iteration"] =
      summary.main_linear_solver_seconds / summary.main_iterations;
#endif
  state.counters["length_m"] = static_cast<double>(scene.steps.size()) * 0.1;
}

constexpr int kCholesky = static_cast<int>(SmootherLinearSolver::kSparseNormalCholesky);
constexpr int kSchur = static_cast<int>(SmootherLinearSolver::kSparseSchur);
constexpr int kEigen = static_cast<int>(SmootherLinearSolver::kEigenSparseNormalCholesky);

// Trajectory length, 7 cameras, both measurement modes.
BENCHMARK(BM_Smoother)
    ->Name("Length")
    ->ArgNames({"m", "cams", "poses", "solver"})
    ->ArgsProduct({{360, 1000, 2000, 5000}, {7}, {0, 1}, {kCholesky}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// Camera count at three laps (m = 0) of a building that grows with it.
BENCHMARK(BM_Smoother)
    ->Name("Cameras")
    ->ArgNames({"m", "cams", "poses", "solver"})
    ->ArgsProduct({{0}, {7, 25, 50, 100}, {0, 1}, {kCholesky}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// The linear solvers on the office-size problem and a 2 km one.
BENCHMARK(BM_Smoother)
    ->Name("Solver")
    ->ArgNames({"m", "cams", "poses", "solver"})
    ->ArgsProduct({{360, 2000}, {7}, {0, 1}, {kCholesky, kSchur, kEigen}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace camnet
