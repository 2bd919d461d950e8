#pragma once
// The caps on every count or size that comes from a file or a flag. A number past its cap would
// allocate without bound or loop for hours with no sign of life; the config and flag validators
// refuse it with the key or flag, the allowed range and the file:line (docs/reliability.md has
// the table). The caps are far above any real use: they exist to turn a typo into an error.

#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace camnet::limits {

// Worker threads of any pool (render, detection, seeds, Ceres, libapriltag's nthreads).
inline constexpr int kMaxThreads = 256;
// Laps of a scenario's route.
inline constexpr int kMaxLaps = 1000;
// Odometry steps of one simulated run (all laps): about 1 GB of records and ground truth.
inline constexpr std::int64_t kMaxSimulationSteps = 5'000'000;
// Shortest odometry step (m) and shortest interval between images (s) a scenario may ask for.
inline constexpr double kMinStepLengthM = 1e-3;
inline constexpr double kMinImageIntervalS = 1e-3;
// Width or height of a camera image (px); 16384 x 16384 is 256 MB of grey pixels.
inline constexpr int kMaxImageSide = 16384;
// Cameras of a scenario (listed or generated) and nodes of a generated graph.
inline constexpr int kMaxCameras = 1000;
// Images of one camera's calibration (manoeuvre images, calibration_images, --max-images).
inline constexpr int kMaxCalibrationImages = 10000;
// Iterations of any solver (smoother, calibration, pose graph).
inline constexpr int kMaxIterations = 100000;
// Seeds of one study.
inline constexpr int kMaxSeeds = 100000;

// Throws std::invalid_argument "<what> = <value>: must be in [lo, hi]" unless lo <= value <= hi.
template <typename T>
void CheckRange(std::string_view what, T value, T lo, T hi, std::string_view why = {}) {
  if (value >= lo && value <= hi) return;
  std::ostringstream message;
  message << what << " = " << value << ": must be in [" << lo << ", " << hi << "]";
  if (!why.empty()) message << " (" << why << ")";
  throw std::invalid_argument(message.str());
}

// The thread count check every pool and option shares.
inline void CheckThreadCount(std::string_view what, int threads) {
  CheckRange(what, threads, 1, kMaxThreads, "threads");
}

}  // namespace camnet::limits
