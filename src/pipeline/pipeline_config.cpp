// YAML for the mapping pipeline and the back-ends (camnet/pipeline/pipeline_config.h).

#include "camnet/pipeline/pipeline_config.h"

#include <stdexcept>

#include "camnet/calib/calibration_config.h"
#include "camnet/detection/detector_config.h"

namespace camnet {

const std::map<std::string, SharedErrorModel>& SharedErrorModelNames() {
  static const std::map<std::string, SharedErrorModel> kNames = {
      {"per_measurement", SharedErrorModel::kPerMeasurement},
      {"camera_bias", SharedErrorModel::kCameraBias},
      {"camera_bias_in_state", SharedErrorModel::kCameraBiasInState}};
  return kNames;
}

std::string SharedErrorModelName(SharedErrorModel model) {
  for (const auto& [name, value] : SharedErrorModelNames()) {
    if (value == model) return name;
  }
  return "unknown";
}

namespace {

DetectionSource ParseDetectionSource(const ConfigNode& node) {
  const std::string name = node.As<std::string>();
  if (name == "auto") return DetectionSource::kAuto;
  if (name == "dataset") return DetectionSource::kDataset;
  if (name == "images") return DetectionSource::kImages;
  node.Fail("detection_source must be one of auto, dataset, images; got '" + name + "'");
}

SharedErrorModel ParseSharedErrorModel(const ConfigNode& node) {
  const std::string name = node.As<std::string>();
  const auto it = SharedErrorModelNames().find(name);
  if (it != SharedErrorModelNames().end()) return it->second;
  node.Fail(
      "shared_error must be one of per_measurement, camera_bias, camera_bias_in_state; got '" +
      name + "'");
}

// Runs Validate and reports a failure at `node`.
template <typename Options>
void ValidateAt(const Options& options, const ConfigNode& node) {
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
}

}  // namespace

MappingPipelineOptions ParsePipelineSection(const ConfigNode& node, MappingPipelineOptions o) {
  node.ExpectMap();
  node.ExpectKeys({"detection_source", "detection_workers", "calibration_images",
                   "min_calibration_points", "calibration_retry_images", "max_calibration_attempts",
                   "intrinsics_in_measurement_covariance", "delayed_camera_placement",
                   "max_detection_odometry_gap_ns", "move_window", "move_min_gated"});
  if (const auto n = node.Optional("detection_source")) {
    o.detection_source = ParseDetectionSource(*n);
  }
  o.detection_workers = node.Get<int>("detection_workers", o.detection_workers);
  o.calibration_images = node.Get<int>("calibration_images", o.calibration_images);
  o.min_calibration_points = node.Get<int>("min_calibration_points", o.min_calibration_points);
  o.calibration_retry_images =
      node.Get<int>("calibration_retry_images", o.calibration_retry_images);
  o.max_calibration_attempts =
      node.Get<int>("max_calibration_attempts", o.max_calibration_attempts);
  o.intrinsics_in_measurement_covariance = node.Get<bool>("intrinsics_in_measurement_covariance",
                                                          o.intrinsics_in_measurement_covariance);
  o.delayed_camera_placement =
      node.Get<bool>("delayed_camera_placement", o.delayed_camera_placement);
  o.max_detection_odometry_gap_ns =
      node.Get<std::int64_t>("max_detection_odometry_gap_ns", o.max_detection_odometry_gap_ns);
  o.move_window = node.Get<int>("move_window", o.move_window);
  o.move_min_gated = node.Get<int>("move_min_gated", o.move_min_gated);
  ValidateAt(o, node);
  return o;
}

EkfOptions ParseEkfSection(const ConfigNode& node, EkfOptions o) {
  node.ExpectMap();
  node.ExpectKeys({"gate_chi2", "shared_error", "first_estimate_jacobians", "iterated_mean",
                   "truth_jacobians", "min_cos_pitch", "symmetry_tolerance"});
  o.gate_chi2 = node.Get<double>("gate_chi2", o.gate_chi2);
  if (const auto n = node.Optional("shared_error")) o.shared_error = ParseSharedErrorModel(*n);
  o.first_estimate_jacobians =
      node.Get<bool>("first_estimate_jacobians", o.first_estimate_jacobians);
  o.iterated_mean = node.Get<bool>("iterated_mean", o.iterated_mean);
  o.truth_jacobians = node.Get<bool>("truth_jacobians", o.truth_jacobians);
  o.min_cos_pitch = node.Get<double>("min_cos_pitch", o.min_cos_pitch);
  o.symmetry_tolerance = node.Get<double>("symmetry_tolerance", o.symmetry_tolerance);
  ValidateAt(o, node);
  return o;
}

EkfOptions WithEkfJacobians(EkfOptions options, const std::string& name) {
  options.first_estimate_jacobians = name != "latest";
  options.first_estimate_propagation = name != "latest";
  options.truth_jacobians = name == "truth";
  if (name != "latest" && name != "first_estimate" && name != "truth") {
    throw std::invalid_argument("unknown EKF Jacobians '" + name +
                                "' (latest, first_estimate or truth)");
  }
  return options;
}

std::string EkfJacobiansName(const EkfOptions& options) {
  if (options.truth_jacobians) return "truth";
  return options.first_estimate_jacobians ? "first_estimate" : "latest";
}

MappingConfig ParseMappingConfig(const ConfigNode& root) {
  root.ExpectMap();
  root.ExpectKeys({"pipeline", "detector", "calibration", "pose_estimate", "ekf", "smoother"});
  MappingConfig config;
  if (const auto n = root.Optional("pipeline")) {
    config.pipeline = ParsePipelineSection(*n, config.pipeline);
  }
  if (const auto n = root.Optional("detector")) {
    config.pipeline.detector = ParseDetectorOptions(*n);
  }
  if (const auto n = root.Optional("calibration")) {
    config.pipeline.calibration = LoadCalibrationOptions(*n);
  }
  if (const auto n = root.Optional("pose_estimate")) {
    config.pipeline.pose_estimate = LoadPoseEstimateOptions(*n);
  }
  if (const auto n = root.Optional("ekf")) config.ekf = ParseEkfSection(*n, config.ekf);
  if (const auto n = root.Optional("smoother")) {
    config.smoothing = ParseSmootherSection(*n, config.smoothing);
  }
  return config;
}

MappingConfig LoadMappingConfig(const std::filesystem::path& yaml_path) {
  return ParseMappingConfig(ConfigNode::LoadFile(yaml_path));
}

MappingConfig LoadMappingConfigFromString(const std::string& yaml_text,
                                          const std::string& source_name) {
  return ParseMappingConfig(ConfigNode::LoadString(yaml_text, source_name));
}

}  // namespace camnet
