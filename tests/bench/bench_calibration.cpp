// Calibration time and accuracy: ours (rigid multi-panel refinement, camnet/calib) against
// cv::calibrateCamera on the per-panel planar views of the same simulated detections
// (tests/calib/opencv_baseline.h), over >= 20 simulated cameras placed by the simulator's
// generator, each calibrated by a Rotation-only manoeuvre (30 images, 0.3 px corner noise).
//
//   BM_CalibrateOurs            CalibrateCamera on one 30-image run (covariance included)
//   BM_CalibrateOpenCv/<iters>  cv::calibrateCamera on the same run's 60 planar views
//   BM_LocalPaths/<camera>      the paper's Table 1 experiment: 10 trials x 30 images of each
//                               local path in front of the mid-range (0) or near (1) test
//                               camera; prints the spread of the estimates over the trials and
//                               the mean reported standard deviation, in % of the true value
//   BM_SideBySide/<iters>       the 20-seed comparison, run once: prints a table (per seed and
//                               mean |error| of fx, fy, cx, cy, their norm, time) to stdout and
//                               reports the means as counters
//
// <iters> is OpenCV's Levenberg-Marquardt iteration limit: 30 is its default; 100 shows where
// its per-view problem drifts to (opencv_baseline.h). The table in docs/calibration.md comes
// from `build/release/bench/bench_calibration --benchmark_filter=SideBySide`.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <vector>

#include "calib/opencv_comparison.h"

namespace camnet {
namespace {

constexpr int kSeeds = 20;

const TargetModel& Target() {
  static const TargetModel target = testing::PaperTarget();
  return target;
}

const CalibrationData& OneRun() {
  static const CalibrationData data = [] {
    const testing::ManoeuvreRun run =
        testing::RunManoeuvre(Target(), LocalPath::kRotationOnly, testing::TestCamera(), 1);
    return testing::ToCalibrationData(Target(), run);
  }();
  return data;
}

void BM_CalibrateOurs(benchmark::State& state) {
  const CalibrationData& data = OneRun();
  const CalibrationOptions options;
  for (auto _ : state) {
    const CalibrationResult result = CalibrateCamera(data, options);
    if (!result.ok()) state.SkipWithError(result.message.c_str());
    benchmark::DoNotOptimize(result.camera.params);
  }
  state.counters["images"] = static_cast<double>(data.images.size());
}
BENCHMARK(BM_CalibrateOurs)->Unit(benchmark::kMillisecond);

void BM_CalibrateOpenCv(benchmark::State& state) {
  const CalibrationData& data = OneRun();
  const CalibrationOptions options;
  int views = 0;
  for (auto _ : state) {
    const testing::OpenCvCalibration cv =
        testing::CalibrateWithOpenCv(data, options.free_distortion, options.min_points_per_view,
                                     static_cast<int>(state.range(0)));
    if (!cv.ok) state.SkipWithError("cv::calibrateCamera failed");
    views = cv.num_views;
    benchmark::DoNotOptimize(cv.camera.params);
  }
  state.counters["views"] = views;
}
BENCHMARK(BM_CalibrateOpenCv)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_LocalPaths(benchmark::State& state) {
  const WorldCamera camera =
      state.range(0) == 0 ? testing::TestCamera() : testing::NearTestCamera();
  constexpr int kTrials = 10;
  const LocalPath paths[] = {LocalPath::kStationary, LocalPath::kOnePanelTranslation,
                             LocalPath::kMultiPanelTranslation, LocalPath::kRotationOnly,
                             LocalPath::kSquare};
  for (auto _ : state) {
    std::printf(
        "\n%s camera, %d trials x 30 images, 0.3 px: %% of the true fx, fy, cx, cy\n"
        "  %-24s %6s | %-31s | %-31s\n",
        state.range(0) == 0 ? "mid-range (2.2 m)" : "near (1.55 m)", kTrials, "path", "refused",
        "spread over trials (1 sigma)", "mean reported std");
    for (const LocalPath path : paths) {
      Eigen::Vector4d sum = Eigen::Vector4d::Zero(), sum_sq = Eigen::Vector4d::Zero();
      Eigen::Vector4d reported = Eigen::Vector4d::Zero();
      int ok = 0, refused = 0;
      for (int trial = 0; trial < kTrials; ++trial) {
        const testing::ManoeuvreRun run =
            testing::RunManoeuvre(Target(), path, camera, 500 + trial);
        const CalibrationResult r =
            CalibrateCamera(testing::ToCalibrationData(Target(), run), CalibrationOptions{});
        if (!r.ok()) {
          ++refused;
          continue;
        }
        ++ok;
        const Eigen::Vector4d relative =
            r.camera.params.head<4>().cwiseQuotient(camera.camera.params.head<4>());
        sum += relative;
        sum_sq += relative.cwiseAbs2();
        reported += r.param_std.head<4>().cwiseQuotient(camera.camera.params.head<4>());
      }
      std::printf("  %-24s %3d/%-2d |", LocalPathName(path), refused, kTrials);
      if (ok >= 2) {
        const Eigen::Vector4d mean = sum / ok;
        const Eigen::Vector4d spread =
            ((sum_sq - ok * mean.cwiseAbs2()) / (ok - 1)).cwiseMax(0.0).cwiseSqrt();
        for (int i = 0; i < 4; ++i) std::printf(" %6.2f ", 100.0 * spread[i]);
        std::printf(" |");
        for (int i = 0; i < 4; ++i) std::printf(" %6.2f ", 100.0 * reported[i] / ok);
      }
      std::printf("\n");
    }
    std::fflush(stdout);
  }
}
BENCHMARK(BM_LocalPaths)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

void PrintRow(const char* label, const Eigen::Vector4d& e, double norm, double seconds) {
  std::printf("  %-8s %8.2f %8.2f %8.2f %8.2f %8.2f %9.3f\n", label, e[0], e[1], e[2], e[3], norm,
              seconds);
}

void BM_SideBySide(benchmark::State& state) {
  const int opencv_iterations = static_cast<int>(state.range(0));
  const CalibrationOptions options;
  for (auto _ : state) {
    Eigen::Vector4d ours = Eigen::Vector4d::Zero(), cv = Eigen::Vector4d::Zero();
    double ours_norm = 0.0, cv_norm = 0.0, ours_s = 0.0, cv_s = 0.0;
    int ours_better = 0, compared = 0, skipped = 0;
    std::printf(
        "\nRotation-only, 30 images, 0.3 px; OpenCV limited to %d iterations.\n"
        "|estimate - truth| in px, time in s\n"
        "  %-4s %-8s %8s %8s %8s %8s %8s %9s\n",
        opencv_iterations, "seed", "", "fx", "fy", "cx", "cy", "norm", "time");
    for (std::uint64_t seed = 0; compared < kSeeds && seed < 100; ++seed) {
      const auto c = testing::CompareOnSeed(Target(), seed, options, opencv_iterations);
      if (!c || !c->BothCalibrated()) {
        ++skipped;
        continue;
      }
      ++compared;
      const Eigen::Vector4d e_ours = c->OursError(), e_cv = c->OpenCvError();
      std::printf("  %-4d (%d images, %d views)\n", static_cast<int>(seed), c->images, c->views);
      PrintRow("ours", e_ours, e_ours.norm(), c->ours_seconds);
      PrintRow("OpenCV", e_cv, e_cv.norm(), c->opencv.seconds);
      ours += e_ours / kSeeds;
      cv += e_cv / kSeeds;
      ours_norm += e_ours.norm() / kSeeds;
      cv_norm += e_cv.norm() / kSeeds;
      ours_s += c->ours_seconds / kSeeds;
      cv_s += c->opencv.seconds / kSeeds;
      ours_better += e_ours.norm() <= e_cv.norm() ? 1 : 0;
    }
    std::printf("  mean over %d seeds (%d placements skipped: no panel in view or a refusal)\n",
                compared, skipped);
    PrintRow("ours", ours, ours_norm, ours_s);
    PrintRow("OpenCV", cv, cv_norm, cv_s);
    std::printf("  ours has the smaller error norm in %d of %d seeds\n\n", ours_better, compared);
    std::fflush(stdout);
    state.counters["seeds"] = compared;
    state.counters["ours_norm_px"] = ours_norm;
    state.counters["opencv_norm_px"] = cv_norm;
    state.counters["ours_s"] = ours_s;
    state.counters["opencv_s"] = cv_s;
    state.counters["ours_better"] = ours_better;
  }
}
BENCHMARK(BM_SideBySide)->Arg(30)->Arg(100)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace camnet
