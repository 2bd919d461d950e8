// YAML for the calibration options: every key read, defaults kept, and each mistake reported
// with the file, line and what is wrong.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "camnet/calib/calibration_config.h"

namespace camnet {
namespace {

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& name, const std::string& text) {
  try {
    LoadCalibrationConfig(WriteTemp(name, text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationConfigTest, ReadsEveryKey) {
  const CalibrationConfig config = LoadCalibrationConfig(WriteTemp("calib_all.yaml",
                                                                   R"(calibration:
  free_distortion: [k1, k2, p1, p2, k3]
  huber_scale_px: 2.5
  min_points_per_view: 12
  max_iterations: 40
  covariance_scaling: known_pixel_sigma
  pixel_sigma_px: 0.5
  min_zhang_relative_sigma4: 1.0e-5
  max_relative_focal_std: 0.2
  max_principal_point_std: 0.3
  max_corner_std_px: 25
pose_estimate:
  min_points: 16
  max_rms_px: 1.5
  huber_scale_px: 1.0
  max_iterations: 20
  covariance_scaling: residual_variance
  pixel_sigma_px: 0.2
)"));
  const CalibrationOptions& c = config.calibration;
  EXPECT_EQ(c.free_distortion, (std::array<bool, 5>{true, true, true, true, true}));
  EXPECT_EQ(c.huber_scale_px, 2.5);
  EXPECT_EQ(c.min_points_per_view, 12);
  EXPECT_EQ(c.max_iterations, 40);
  EXPECT_EQ(c.covariance_scaling, CovarianceScaling::kKnownPixelSigma);
  EXPECT_EQ(c.pixel_sigma_px, 0.5);
  EXPECT_EQ(c.min_zhang_relative_sigma4, 1e-5);
  EXPECT_EQ(c.max_relative_focal_std, 0.2);
  EXPECT_EQ(c.max_principal_point_std, 0.3);
  EXPECT_EQ(c.max_corner_std_px, 25.0);
  const PoseEstimateOptions& p = config.pose_estimate;
  EXPECT_EQ(p.min_points, 16);
  EXPECT_EQ(p.max_rms_px, 1.5);
  EXPECT_EQ(p.huber_scale_px, 1.0);
  EXPECT_EQ(p.max_iterations, 20);
  EXPECT_EQ(p.covariance_scaling, CovarianceScaling::kResidualVariance);
  EXPECT_EQ(p.pixel_sigma_px, 0.2);
}

TEST(CalibrationConfigTest, MissingKeysKeepTheDefaults) {
  const CalibrationConfig config = LoadCalibrationConfig(
      WriteTemp("calib_partial.yaml", "calibration:\n  free_distortion: [p2]\n"));
  EXPECT_EQ(config.calibration.free_distortion,
            (std::array<bool, 5>{false, false, false, true, false}));
  const CalibrationOptions defaults;
  EXPECT_EQ(config.calibration.huber_scale_px, defaults.huber_scale_px);
  EXPECT_EQ(config.calibration.max_relative_focal_std, defaults.max_relative_focal_std);
  EXPECT_EQ(config.pose_estimate.min_points, PoseEstimateOptions{}.min_points);
}

TEST(CalibrationConfigTest, MistakesNameTheFileAndLine) {
  std::string e = ErrorOf("calib_typo.yaml", "calibration:\n  huber_scale: 1.0\n");
  EXPECT_NE(e.find("calib_typo.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("huber_scale"), std::string::npos) << e;

  e = ErrorOf("calib_scaling.yaml", "pose_estimate:\n  covariance_scaling: guess\n");
  EXPECT_NE(e.find("calib_scaling.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("known_pixel_sigma"), std::string::npos) << e;

  e = ErrorOf("calib_coeff.yaml", "calibration:\n  free_distortion: [k1, k4]\n");
  EXPECT_NE(e.find("calib_coeff.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("k4"), std::string::npos) << e;

  e = ErrorOf("calib_twice.yaml", "calibration:\n  free_distortion: [k1, k1]\n");
  EXPECT_NE(e.find("twice"), std::string::npos) << e;

  e = ErrorOf("calib_value.yaml", "calibration:\n  pixel_sigma_px: -1\n");
  EXPECT_NE(e.find("calib_value.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("pixel_sigma_px"), std::string::npos) << e;

  e = ErrorOf("calib_type.yaml", "calibration:\n  max_iterations: many\n");
  EXPECT_NE(e.find("calib_type.yaml:2:"), std::string::npos) << e;

  e = ErrorOf("calib_top.yaml", "calibrate: {}\n");
  EXPECT_NE(e.find("calibrate"), std::string::npos) << e;
}

}  // namespace
}  // namespace camnet
