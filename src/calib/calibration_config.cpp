#include "camnet/calib/calibration_config.h"

#include <array>
#include <stdexcept>
#include <string>

namespace camnet {
namespace {

CovarianceScaling ParseScaling(const ConfigNode& node) {
  const std::string value = node.As<std::string>();
  if (value == "residual_variance") return CovarianceScaling::kResidualVariance;
  if (value == "known_pixel_sigma") return CovarianceScaling::kKnownPixelSigma;
  node.Fail("covariance_scaling must be 'residual_variance' or 'known_pixel_sigma', got '" + value +
            "'");
}

std::array<bool, 5> ParseFreeDistortion(const ConfigNode& node) {
  static const std::array<const char*, 5> kNames = {"k1", "k2", "p1", "p2", "k3"};
  node.Check(node.IsSequence(), "free_distortion must be a list of k1, k2, p1, p2, k3");
  std::array<bool, 5> free = {false, false, false, false, false};
  for (std::size_t i = 0; i < node.size(); ++i) {
    const ConfigNode item = node.at(i);
    const std::string name = item.As<std::string>();
    bool known = false;
    for (std::size_t k = 0; k < kNames.size(); ++k) {
      if (name != kNames[k]) continue;
      item.Check(!free[k], "distortion coefficient '" + name + "' listed twice");
      free[k] = true;
      known = true;
    }
    item.Check(known, "unknown distortion coefficient '" + name +
                          "' (expected one of: k1, k2, p1, p2, k3)");
  }
  return free;
}

// Runs Validate() and reports its complaint at the section's position.
template <typename Options>
void ValidateAt(const ConfigNode& node, const Options& options) {
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
}

}  // namespace

CalibrationOptions LoadCalibrationOptions(const ConfigNode& node) {
  node.ExpectMap();
  node.ExpectKeys({"free_distortion", "huber_scale_px", "min_points_per_view", "max_iterations",
                   "covariance_scaling", "pixel_sigma_px", "min_zhang_relative_sigma4",
                   "min_plane_orientation_spread_deg", "max_relative_focal_std",
                   "max_principal_point_std", "max_corner_std_px"});
  CalibrationOptions o;
  if (const auto n = node.Optional("free_distortion")) o.free_distortion = ParseFreeDistortion(*n);
  o.huber_scale_px = node.Get<double>("huber_scale_px", o.huber_scale_px);
  o.min_points_per_view = node.Get<int>("min_points_per_view", o.min_points_per_view);
  o.max_iterations = node.Get<int>("max_iterations", o.max_iterations);
  if (const auto n = node.Optional("covariance_scaling")) o.covariance_scaling = ParseScaling(*n);
  o.pixel_sigma_px = node.Get<double>("pixel_sigma_px", o.pixel_sigma_px);
  o.min_zhang_relative_sigma4 =
      node.Get<double>("min_zhang_relative_sigma4", o.min_zhang_relative_sigma4);
  o.max_relative_focal_std = node.Get<double>("max_relative_focal_std", o.max_relative_focal_std);
  o.min_plane_orientation_spread_deg =
      node.Get<double>("min_plane_orientation_spread_deg", o.min_plane_orientation_spread_deg);
  o.max_principal_point_std =
      node.Get<double>("max_principal_point_std", o.max_principal_point_std);
  o.max_corner_std_px = node.Get<double>("max_corner_std_px", o.max_corner_std_px);
  ValidateAt(node, o);
  return o;
}

PoseEstimateOptions LoadPoseEstimateOptions(const ConfigNode& node) {
  node.ExpectMap();
  node.ExpectKeys({"min_points", "max_rms_px", "huber_scale_px", "max_iterations",
                   "covariance_scaling", "pixel_sigma_px", "max_outlier_tags"});
  PoseEstimateOptions o;
  o.min_points = node.Get<int>("min_points", o.min_points);
  o.max_rms_px = node.Get<double>("max_rms_px", o.max_rms_px);
  o.huber_scale_px = node.Get<double>("huber_scale_px", o.huber_scale_px);
  o.max_iterations = node.Get<int>("max_iterations", o.max_iterations);
  if (const auto n = node.Optional("covariance_scaling")) o.covariance_scaling = ParseScaling(*n);
  o.pixel_sigma_px = node.Get<double>("pixel_sigma_px", o.pixel_sigma_px);
  o.max_outlier_tags = node.Get<int>("max_outlier_tags", o.max_outlier_tags);
  ValidateAt(node, o);
  return o;
}

CalibrationConfig LoadCalibrationConfig(const std::filesystem::path& yaml_path) {
  const ConfigNode root = ConfigNode::LoadFile(yaml_path);
  root.ExpectMap();
  root.ExpectKeys({"calibration", "pose_estimate"});
  CalibrationConfig config;
  if (const auto n = root.Optional("calibration")) config.calibration = LoadCalibrationOptions(*n);
  if (const auto n = root.Optional("pose_estimate")) {
    config.pose_estimate = LoadPoseEstimateOptions(*n);
  }
  return config;
}

}  // namespace camnet
