#pragma once
// YAML for `camnet map --config FILE`: the pipeline's options and the back-ends' tuning. Every
// section and key is optional (the defaults of the structs stay); unknown keys and bad values
// throw ConfigError "file:line:col: what is wrong".
//
//   pipeline:
//     detection_source: auto          # auto | dataset | images
//     detection_workers: 2
//     calibration_images: 30
//     min_calibration_points: 24
//     calibration_retry_images: 30
//     max_calibration_attempts: 3
//     intrinsics_in_measurement_covariance: true
//     delayed_camera_placement: true
//     max_detection_odometry_gap_ns: 0
//     move_window: 0                  # moved-camera test: window of innovations (0: off)
//     move_min_gated: 6               # gated out of them that declare the camera moved
//   detector: {...}        # camnet/detection/detector_config.h
//   calibration: {...}     # camnet/calib/calibration_config.h
//   pose_estimate: {...}   # camnet/calib/calibration_config.h
//   ekf:
//     gate_chi2: 22.4577   # chi-square (6 dof) gate on r^T S^-1 r; .inf disables gating
//     shared_error: camera_bias   # per_measurement | camera_bias | camera_bias_in_state
//     first_estimate_jacobians: true
//     iterated_mean: false     # the mean by Gauss-Newton on the update's cost (EkfOptions)
//     truth_jacobians: false   # diagnosis: Jacobians at the ground truth (the ideal EKF)
//     min_cos_pitch: 1.0e-7
//     symmetry_tolerance: 1.0e-9

#include <filesystem>
#include <map>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/estimation/ekf/ekf_options.h"
#include "camnet/pipeline/pipeline_options.h"
#include "camnet/pipeline/smoothing.h"

namespace camnet {

struct MappingConfig {
  MappingPipelineOptions pipeline;
  EkfOptions ekf;
  SmoothingOptions smoothing;  // the `smoother:` section
};

// The whole document (a mapping with the optional sections above).
MappingConfig ParseMappingConfig(const ConfigNode& root);
MappingConfig LoadMappingConfig(const std::filesystem::path& yaml_path);
MappingConfig LoadMappingConfigFromString(const std::string& yaml_text,
                                          const std::string& source_name);

// The sections on their own (each node is the section's mapping). Fields not named keep the
// values already in `base`.
MappingPipelineOptions ParsePipelineSection(const ConfigNode& node,
                                            MappingPipelineOptions base = {});
EkfOptions ParseEkfSection(const ConfigNode& node, EkfOptions base = {});
SmoothingOptions ParseSmootherSection(const ConfigNode& node, SmoothingOptions base = {});

// Where the EKF's Jacobians are evaluated, by name: "latest" (the plain EKF of the paper),
// "first_estimate" (the default) or "truth" (the ideal EKF: diagnosis in simulation only).
// Returns `options` with the matching switches; throws std::invalid_argument for another name.
EkfOptions WithEkfJacobians(EkfOptions options, const std::string& name);
// The name of where `options` evaluates the Jacobians: "truth" with truth_jacobians, else
// "first_estimate" or "latest" by first_estimate_jacobians (first_estimate_propagation is
// reported on its own).
std::string EkfJacobiansName(const EkfOptions& options);

// The names the YAML and the command line use for the EKF's shared-error models and the
// smoother's choices.
const std::map<std::string, SharedErrorModel>& SharedErrorModelNames();
std::string SharedErrorModelName(SharedErrorModel model);
const std::map<std::string, SmootherMeasurements>& SmootherMeasurementNames();
const std::map<std::string, SmootherRobotPoses>& SmootherRobotPoseNames();
const std::map<std::string, SmootherIntrinsics>& SmootherIntrinsicsNames();
const std::map<std::string, SmootherInitialization>& SmootherInitializationNames();
const std::map<std::string, SmootherLinearSolver>& SmootherSolverNames();

}  // namespace camnet
