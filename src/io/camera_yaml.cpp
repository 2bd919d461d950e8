// Writing OpenCV FileStorage camera files. OpenCV's own writer produces them, so OpenCV's
// readers and the calibration sample's format are matched byte for byte, and doubles are
// printed with 17 significant digits (%.16e), enough to read back the same bits. Reading is
// camera_yaml_reader.cpp, with yaml-cpp: no OpenCV parser ever sees a user's file.

#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "camnet/io/atomic_file.h"
#include "camnet/io/camera_yaml.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDistortionModel = "plumb_bob";

// ---------------------------------------------------------------- writing

void CheckWritable(const CameraCalibrationFile& file) {
  file.camera.Validate();
  if (file.param_std && (!file.param_std->allFinite() || (file.param_std->array() < 0.0).any())) {
    throw std::invalid_argument("WriteCameraYaml: param_std must be finite and non-negative");
  }
  if (file.rms_px && !(std::isfinite(*file.rms_px) && *file.rms_px >= 0.0)) {
    throw std::invalid_argument("WriteCameraYaml: rms_px must be finite and non-negative");
  }
  if (file.num_images && *file.num_images < 0) {
    throw std::invalid_argument("WriteCameraYaml: num_images must be non-negative");
  }
  // OpenCV's YAML writer does not escape strings: quotes, brackets or control characters in the
  // name would corrupt the file, so only the characters of ROS/Kalibr camera names are allowed.
  for (const char c : file.camera_name) {
    const bool ok =
        std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/';
    if (!ok) {
      throw std::invalid_argument("WriteCameraYaml: camera_name '" + file.camera_name +
                                  "' may contain only letters, digits and _ - . /");
    }
  }
}

cv::Mat RowMatrix(const Eigen::VectorXd& v) {
  cv::Mat m(1, static_cast<int>(v.size()), CV_64F);
  for (int i = 0; i < v.size(); ++i) m.at<double>(0, i) = v[i];
  return m;
}

std::string FormatCameraYaml(const CameraCalibrationFile& file) {
  cv::FileStorage storage(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  if (!file.camera_name.empty()) storage << "camera_name" << file.camera_name;
  storage << "image_width" << file.camera.width;
  storage << "image_height" << file.camera.height;
  cv::Mat K(3, 3, CV_64F);
  const Eigen::Matrix3d K_eigen = file.camera.K();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = K_eigen(r, c);
  storage << "camera_matrix" << K;
  storage << "distortion_model" << kDistortionModel;
  storage << "distortion_coefficients" << RowMatrix(file.camera.Distortion());
  if (file.param_std) storage << "intrinsics_std" << RowMatrix(*file.param_std);
  if (file.rms_px) storage << "avg_reprojection_error" << *file.rms_px;
  if (file.num_images) storage << "nframes" << *file.num_images;
  return storage.releaseAndGetString();
}

}  // namespace

void WriteCameraYaml(const fs::path& path, const CameraCalibrationFile& file) {
  CheckWritable(file);
  WriteFileAtomically(path, FormatCameraYaml(file));
}

}  // namespace camnet
