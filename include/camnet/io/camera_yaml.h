#pragma once
// Camera intrinsics as OpenCV FileStorage YAML, the file OpenCV's calibration sample writes and
// ROS users load:
//
//   %YAML:1.0
//   ---
//   camera_name: "cam0"                     (optional)
//   image_width: 640
//   image_height: 480
//   camera_matrix: !!opencv-matrix          3x3, [fx 0 cx; 0 fy cy; 0 0 1]
//   distortion_model: plumb_bob             (written for ROS readers; checked if present)
//   distortion_coefficients: !!opencv-matrix   1x5, k1 k2 p1 p2 k3
//   intrinsics_std: !!opencv-matrix         1x9, std of [fx fy cx cy k1 k2 p1 p2 k3] (optional)
//   avg_reprojection_error: 0.21            RMS reprojection error in px (optional)
//   nframes: 30                             images used by the calibration (optional)
//
// Reading is lenient where other writers differ and strict where values matter: unknown keys
// (OpenCV's sample adds calibration_time, flags, per-view errors...) are ignored; matrices may
// carry the !!opencv-matrix tag or be plain {rows, cols, data} maps as in ROS camera_info YAML;
// distortion may have 4, 5, 8, 12 or 14 coefficients as long as the ones this model lacks are 0.

#include <filesystem>
#include <optional>
#include <string>

#include "camnet/camera/camera_model.h"

namespace camnet {

struct CameraCalibrationFile {
  CameraModel camera;
  std::optional<IntrinsicsVector> param_std;  // `intrinsics_std`, same order as params
  std::optional<double> rms_px;               // `avg_reprojection_error`, px
  std::optional<int> num_images;              // `nframes`
  std::string camera_name;                    // `camera_name`, written only if not empty
};

// Writes atomically: the text goes to `<path>.tmp`, is flushed to disk, then renamed over
// `path`, so a crash leaves either the old file or the new one, never half of one. Throws
// std::invalid_argument if the camera fails Validate() or param_std/rms_px/num_images are
// negative or non-finite, std::runtime_error if the file cannot be written.
void WriteCameraYaml(const std::filesystem::path& path, const CameraCalibrationFile& file);

// Reads and validates a camera file with yaml-cpp (OpenCV's FileStorage parser is not used: it
// can hang on malformed text). Throws camnet::ConfigError (camnet/config/config_node.h) naming
// the file, line, column and key, e.g. "cam0.yaml:3:1: missing key 'camera_matrix'",
// "cam0.yaml:5:3: camera_matrix: must be 3x3, got 3x4" or
// "cam0.yaml:4:9: YAML syntax error: ...". OpenCV's XML form is refused.
CameraCalibrationFile ReadCameraYaml(const std::filesystem::path& path);

}  // namespace camnet
