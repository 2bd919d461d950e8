#pragma once
// One seed of the side-by-side with cv::calibrateCamera (opencv_baseline.h), shared by
// opencv_comparison_test.cpp and tests/bench/bench_calibration.cpp: a camera placed by the
// simulator's generator (RandomCamera), the Rotation-only manoeuvre with 0.3 px corner noise,
// ours and OpenCV on the same detections, each timed.

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include "calib/calib_sim_runs.h"
#include "calib/opencv_baseline.h"
#include "camnet/calib/camera_calibrator.h"

namespace camnet::testing {

struct SeedComparison {
  std::uint64_t seed = 0;
  int images = 0;
  int views = 0;  // planar (image, panel) views OpenCV got
  IntrinsicsVector truth = IntrinsicsVector::Zero();
  CalibrationResult ours;
  double ours_seconds = 0.0;  // CalibrateCamera, covariance included
  OpenCvCalibration opencv;   // opencv.seconds: calibrateCamera alone

  bool BothCalibrated() const { return ours.ok() && opencv.ok; }
  Eigen::Vector4d OursError() const { return (ours.camera.params - truth).head<4>().cwiseAbs(); }
  Eigen::Vector4d OpenCvError() const {
    return (opencv.camera.params - truth).head<4>().cwiseAbs();
  }
};

// Ours and OpenCV on one manoeuvre run in front of `camera` (noise drawn from `noise_seed`).
inline SeedComparison CompareOnCamera(const TargetModel& target, const WorldCamera& camera,
                                      std::uint64_t noise_seed, const CalibrationOptions& options,
                                      int opencv_iterations = 30) {
  const ManoeuvreRun run = RunManoeuvre(target, LocalPath::kRotationOnly, camera, noise_seed);
  SeedComparison c;
  c.seed = noise_seed;
  c.truth = run.camera.camera.params;
  const CalibrationData data = ToCalibrationData(target, run);
  c.images = static_cast<int>(data.images.size());
  const auto start = std::chrono::steady_clock::now();
  c.ours = CalibrateCamera(data, options);
  c.ours_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  c.opencv = CalibrateWithOpenCv(data, options.free_distortion, options.min_points_per_view,
                                 opencv_iterations);
  c.views = c.opencv.num_views;
  return c;
}

// The camera placed by RandomCamera(seed), noise from 1000 + seed; nullopt when the placement
// shows the robot no panel (nothing to calibrate).
inline std::optional<SeedComparison> CompareOnSeed(const TargetModel& target, std::uint64_t seed,
                                                   const CalibrationOptions& options,
                                                   int opencv_iterations = 30) {
  try {
    SeedComparison c =
        CompareOnCamera(target, RandomCamera(seed), 1000 + seed, options, opencv_iterations);
    c.seed = seed;
    return c;
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

}  // namespace camnet::testing
