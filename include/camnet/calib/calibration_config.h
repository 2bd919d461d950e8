#pragma once
// YAML for the calibration options. Every key is optional (the struct's default stays) and
// checked; an unknown key or a bad value throws ConfigError "file:line:col: what is wrong".
//
//   calibration:
//     free_distortion: [k1]               # any subset of k1 k2 p1 p2 k3
//     huber_scale_px: 1.0                 # <= 0: plain least squares
//     min_points_per_view: 8
//     max_iterations: 100
//     covariance_scaling: residual_variance   # or known_pixel_sigma
//     pixel_sigma_px: 0.3
//     min_zhang_relative_sigma4: 1.0e-6
//     min_plane_orientation_spread_deg: 5.0
//     max_relative_focal_std: 0.10
//     max_principal_point_std: 0.10
//     max_corner_std_px: 0.0              # 0: reported, not tested
//   pose_estimate:
//     min_points: 8
//     max_rms_px: 2.0
//     huber_scale_px: 0.0
//     max_iterations: 50
//     covariance_scaling: known_pixel_sigma
//     pixel_sigma_px: 0.3

#include <filesystem>

#include "camnet/calib/calibration_options.h"
#include "camnet/config/config_node.h"

namespace camnet {

// `node` is the `calibration:` mapping.
CalibrationOptions LoadCalibrationOptions(const ConfigNode& node);
// `node` is the `pose_estimate:` mapping.
PoseEstimateOptions LoadPoseEstimateOptions(const ConfigNode& node);

// A whole file with the two optional top-level sections above.
struct CalibrationConfig {
  CalibrationOptions calibration;
  PoseEstimateOptions pose_estimate;
};
CalibrationConfig LoadCalibrationConfig(const std::filesystem::path& yaml_path);

}  // namespace camnet
