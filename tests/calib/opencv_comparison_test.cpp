// Side by side with cv::calibrateCamera on the per-panel planar views of the same simulated
// detections (opencv_baseline.h), over 20 simulated cameras placed as the simulator places them
// (2.0-2.3 m up, 1.3-1.6 m standoff, random intrinsics jitter and mild distortion), each
// calibrated by a Rotation-only manoeuvre with 0.3 px corner noise. Using the target's rigidity
// (6 pose unknowns per image instead of 6 per panel view) must make ours at least as accurate.
// tests/bench/bench_calibration.cpp prints the same comparison with timings (docs/calibration.md).

#include <gtest/gtest.h>

#include "calib/calib_sim_runs.h"
#include "calib/opencv_baseline.h"
#include "camnet/calib/camera_calibrator.h"

namespace camnet {
namespace {

TEST(OpenCvComparisonTest, RigidMultiPanelCalibrationIsAtLeastAsAccurate) {
  const TargetModel target = testing::PaperTarget();
  const CalibrationOptions options;
  constexpr int kSeeds = 20;
  Eigen::Vector4d ours_error = Eigen::Vector4d::Zero();
  Eigen::Vector4d opencv_error = Eigen::Vector4d::Zero();
  double ours_norm = 0.0, opencv_norm = 0.0;
  int compared = 0;
  for (std::uint64_t seed = 0; compared < kSeeds && seed < 100; ++seed) {
    testing::ManoeuvreRun run;
    try {
      run = testing::RunManoeuvre(target, LocalPath::kRotationOnly, testing::RandomCamera(seed),
                                  1000 + seed);
    } catch (const std::runtime_error&) {
      continue;  // this placement shows the robot no panel: nothing to calibrate
    }
    const CalibrationData data = testing::ToCalibrationData(target, run);
    const CalibrationResult ours = CalibrateCamera(data, options);
    const testing::OpenCvCalibration cv =
        testing::CalibrateWithOpenCv(data, options.free_distortion);
    // Both must produce a camera for the pair to count; ours refusing is allowed only where
    // the data really is weak, which the refusal tests cover.
    if (!ours.ok() || !cv.ok) continue;
    const IntrinsicsVector& truth = run.camera.camera.params;
    const Eigen::Vector4d e_ours = (ours.camera.params - truth).head<4>().cwiseAbs();
    const Eigen::Vector4d e_cv = (cv.camera.params - truth).head<4>().cwiseAbs();
    ours_error += e_ours / kSeeds;
    opencv_error += e_cv / kSeeds;
    ours_norm += e_ours.norm() / kSeeds;
    opencv_norm += e_cv.norm() / kSeeds;
    ++compared;
  }
  ASSERT_EQ(compared, kSeeds);
  RecordProperty("ours_mean_abs_error_fx_fy_cx_cy", ::testing::PrintToString(std::vector<double>(
                                                        ours_error.data(), ours_error.data() + 4)));
  RecordProperty(
      "opencv_mean_abs_error_fx_fy_cx_cy",
      ::testing::PrintToString(std::vector<double>(opencv_error.data(), opencv_error.data() + 4)));
  // Mean over seeds of |(dfx, dfy, dcx, dcy)|, px; 0.1 px of slack for the draw.
  EXPECT_LE(ours_norm, opencv_norm + 0.1) << "ours " << ours_norm << " px, OpenCV " << opencv_norm;
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(ours_error[i], opencv_error[i] + 0.25) << "parameter " << i;
  }
}

}  // namespace
}  // namespace camnet
