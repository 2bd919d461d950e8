// What an online mapping session and a planner pay between two solves of the office-size
// network (the synthetic 360 m, 7-camera run of bench_smoother: 3.6k poses, 33k corners):
//
//   Resolve/event:0  the run solved up to 3 s before the robot's last camera pass ends, then
//                    those 3 s of driving (10 odometry steps and the detections they bring),
//                    then Solve() again: the timed re-solve;
//   Resolve/event:1  camera 6 held back until its pass in the last lap, the run solved up to
//                    that pass, then the camera's first detection (AddCamera) and Solve();
//   Marginals/...    after a re-solve, the joint covariance of the robot and three cameras a
//                    planner asks for: state:0 right after the solve, state:1 after one more
//                    odometry step (the estimate has a new pose: factored anew).
//
// Built against a commit before issue 15 (CAMNET_BENCH_BASELINE, apps/scripts/bench_baseline.sh)
// the marginal query is CamerasCovariance plus RobotCameraCovariance per camera, what that seam
// offered. Only the last Solve() (or the marginal query) is timed; recording and the first solve
// are not. Counters: solve_s / covariance_s split Solve()'s wall time, cpu_s is the thread's CPU
// time of the timed call, iterations Levenberg-Marquardt's (warm start included).
//
//   build/<dir>/bench/bench_smoother_incremental
// Figures and discussion: docs/performance.md.

#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::MakeScene;
using smoother_testing::MeasurementOf;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

constexpr int kHeldBackCamera = 6;
constexpr int kDriveSteps = 10;  // 3 s at the scene's 0.3 s per step

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// bench_smoother's Length/360 scene.
const Scene& OfficeScene() {
  static const Scene scene = [] {
    SceneOptions o;
    o.width_m = 12.0;
    o.height_m = 8.0;
    o.num_cameras = 7;
    o.laps = 9;
    o.max_images_per_pass = 10;
    o.seed = 7;
    return MakeScene(o);
  }();
  return scene;
}

// One past the last step with a detection.
std::size_t EndOfLastPass(const Scene& scene) {
  std::size_t end = 0;
  for (std::size_t k = 0; k < scene.steps.size(); ++k) {
    if (!scene.steps[k].images.empty()) end = k + 1;
  }
  return end;
}

// The step of the held-back camera's first image in the last lap.
std::size_t HeldBackCameraStep(const Scene& scene) {
  std::size_t last_pass = 0;
  bool seen_before = false;
  for (std::size_t k = 0; k < scene.steps.size(); ++k) {
    bool sees = false;
    for (const auto& image : scene.steps[k].images) sees = sees || image.cam == kHeldBackCamera;
    if (sees && !seen_before) last_pass = k;
    seen_before = sees;
  }
  return last_pass;
}

// Feeds steps [begin, end) as the pipeline would; the held-back camera's images before
// `camera_from` are dropped (it was occluded).
void Feed(const Scene& scene, std::size_t begin, std::size_t end, std::size_t camera_from,
          NetworkSmoother& smoother) {
  for (std::size_t k = begin; k < end; ++k) {
    const auto& step = scene.steps[k];
    smoother.Propagate(step.t_ns, step.increment, step.increment_covariance);
    for (const ImageObservation& image : step.images) {
      if (image.cam == kHeldBackCamera && k < camera_from) continue;
      const auto z = MeasurementOf(scene, image);
      if (!z) continue;
      const Observation observation{*z, &image};
      if (smoother.HasCamera(image.cam)) {
        smoother.Observe(observation);
      } else {
        smoother.AddCamera(observation, &scene.cameras.at(image.cam).calibrated);
      }
    }
  }
}

// A smoother that has solved the run up to the event, and the steps the event adds.
struct Prepared {
  std::unique_ptr<NetworkSmoother> smoother;
  std::size_t event_begin = 0, event_end = 0, camera_from = 0;
};

Prepared Prepare(int event) {
  const Scene& scene = OfficeScene();
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  Prepared p;
  p.smoother = std::make_unique<NetworkSmoother>(scene.start, Mat3::Zero(), scene.t0_ns,
                                                 &scene.target, options);
  for (const auto& camera : scene.cameras) {
    p.smoother->SetIntrinsicsPrior(camera.cam, camera.calibration_covariance);
  }
  if (event == 0) {
    p.event_end = EndOfLastPass(scene);
    p.event_begin = p.event_end - kDriveSteps;
    p.camera_from = 0;
  } else {
    p.camera_from = HeldBackCameraStep(scene);
    p.event_begin = p.camera_from;
    p.event_end = p.camera_from + 1;
  }
  Feed(scene, 0, p.event_begin, p.camera_from, *p.smoother);
  p.smoother->Solve();
  return p;
}

void BM_Resolve(benchmark::State& state) {
  const int event = static_cast<int>(state.range(0));
  SmootherSummary summary;
  double solve = 0.0, covariance = 0.0, cpu = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Prepared p = Prepare(event);
    Feed(OfficeScene(), p.event_begin, p.event_end, p.camera_from, *p.smoother);
    state.ResumeTiming();
    const double cpu_start = ThreadCpuSeconds();
    summary = p.smoother->Solve();
    cpu += ThreadCpuSeconds() - cpu_start;
    solve += summary.solve_seconds;
    covariance += summary.covariance_seconds;
    if (!summary.usable || !summary.covariance_ok) state.SkipWithError(summary.message.c_str());
    state.PauseTiming();
    p.smoother.reset();
    state.ResumeTiming();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["solve_s"] = solve / n;
  state.counters["covariance_s"] = covariance / n;
  state.counters["cpu_s"] = cpu / n;
  state.counters["iterations"] = summary.iterations;
#ifndef CAMNET_BENCH_BASELINE  // (apps/scripts/bench_baseline.sh: a commit without these)
  // The corner stage: iterations, Ceres' total, and its evaluation and linear-solver parts.
  state.counters["main_iterations"] = summary.main_iterations;
  state.counters["main_s"] = summary.main_seconds;
  state.counters["main_eval_s"] = summary.main_evaluation_seconds;
  state.counters["main_linear_s"] = summary.main_linear_solver_seconds;
#endif
  state.counters["cameras"] = summary.num_cameras;
  state.counters["corners"] = summary.num_corner_residuals;
}
BENCHMARK(BM_Resolve)
    ->Name("Resolve")
    ->ArgName("event")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// What a planner asks after a re-solve: the robot with three cameras.
const std::vector<int> kPlannerCameras = {1, 3, 5};

void BM_Marginals(benchmark::State& state) {
  const bool moved = state.range(0) != 0;
  Prepared p = Prepare(0);
  const Scene& scene = OfficeScene();
  Feed(scene, p.event_begin, p.event_end, p.camera_from, *p.smoother);
  p.smoother->Solve();
  std::int64_t t = scene.steps.back().t_ns;
  double cpu = 0.0;
  for (auto _ : state) {
    if (moved) {
      // One more step: a new pose variable, so the question meets a grown problem.
      state.PauseTiming();
      t += 300'000'000;
      p.smoother->Propagate(t, Pose2{0.1, 0.0, 0.0}, scene.steps.back().increment_covariance);
      state.ResumeTiming();
    }
    const double cpu_start = ThreadCpuSeconds();
#ifndef CAMNET_BENCH_BASELINE
    benchmark::DoNotOptimize(p.smoother->RobotCamerasCovariance(kPlannerCameras));
#else
    // Before RobotCamerasCovariance: the cameras' joint, and the robot rows one camera at a time.
    benchmark::DoNotOptimize(p.smoother->CamerasCovariance(kPlannerCameras));
    for (int cam : kPlannerCameras) {
      benchmark::DoNotOptimize(p.smoother->RobotCameraCovariance(cam));
    }
#endif
    cpu += ThreadCpuSeconds() - cpu_start;
  }
  state.counters["cpu_s"] = cpu / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Marginals)
    ->Name("Marginals")
    ->ArgName("state")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

}  // namespace
}  // namespace camnet
