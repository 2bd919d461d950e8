// Side by side with cv::calibrateCamera on the per-panel planar views of the same simulated
// detections (opencv_baseline.h): the Rotation-only manoeuvre with 0.3 px corner noise. Using
// the target's rigidity (6 pose unknowns per image instead of 6 per panel view) must make ours
// at least as accurate.
//
// The test runs three noise draws in front of the near test camera (1.55 m from the target,
// ~22 px tags), where the manoeuvre determines the intrinsics well and the comparison measures
// the methods rather than the draw: ours is 3-10 times closer to the truth there. It is not the
// whole picture. At the simulator's mid-range placements (2.2 m, ~17 px tags) both methods are
// poorly conditioned and the seed dominates: over 20 random placements ours has the smaller
// error norm on average (17.5 vs 25.4 px) and in 13 of 20 seeds, but not in every seed, and its
// mean cy error is no better (10.8 vs 10.4 px). That full comparison, with timings, is
// tests/bench/bench_calibration.cpp (docs/calibration.md has the table). OpenCV needs ~2.5 s of
// CPU per run (opencv_baseline.h), which is why the test stops at three.

#include <gtest/gtest.h>

#include "calib/opencv_comparison.h"

namespace camnet {
namespace {

TEST(OpenCvComparisonTest, RigidMultiPanelCalibrationIsAtLeastAsAccurate) {
  const TargetModel target = testing::PaperTarget();
  const WorldCamera camera = testing::NearTestCamera();
  const CalibrationOptions options;
  constexpr int kSeeds = 3;
  Eigen::Vector4d ours_error = Eigen::Vector4d::Zero();
  Eigen::Vector4d opencv_error = Eigen::Vector4d::Zero();
  double ours_norm = 0.0, opencv_norm = 0.0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const testing::SeedComparison c = testing::CompareOnCamera(target, camera, seed, options);
    ASSERT_TRUE(c.ours.ok()) << c.ours.message;
    ASSERT_TRUE(c.opencv.ok) << "seed " << seed;
    ours_error += c.OursError() / kSeeds;
    opencv_error += c.OpenCvError() / kSeeds;
    ours_norm += c.OursError().norm() / kSeeds;
    opencv_norm += c.OpenCvError().norm() / kSeeds;
  }
  RecordProperty("ours_mean_abs_error_fx_fy_cx_cy", ::testing::PrintToString(std::vector<double>(
                                                        ours_error.data(), ours_error.data() + 4)));
  RecordProperty(
      "opencv_mean_abs_error_fx_fy_cx_cy",
      ::testing::PrintToString(std::vector<double>(opencv_error.data(), opencv_error.data() + 4)));
  // Mean over the draws of |(dfx, dfy, dcx, dcy)|, and of each parameter's |error|, px.
  EXPECT_LE(ours_norm, opencv_norm) << "ours " << ours_norm << " px, OpenCV " << opencv_norm;
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(ours_error[i], opencv_error[i]) << "parameter " << i;
  }
}

}  // namespace
}  // namespace camnet
