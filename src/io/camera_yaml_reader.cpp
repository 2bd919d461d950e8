// Reading OpenCV FileStorage camera files with yaml-cpp (through ConfigNode), not with OpenCV's
// FileStorage parser: OpenCV 4.6's parser never returned on some malformed files found by
// fuzzing (tests/fuzz/corpus/camera_yaml/regression-opencv-hang*), and it reports errors as
// assertions without the key. What OpenCV's YAML has that YAML 1.2 lacks is small: the
// "%YAML:1.0" directive (blanked here, keeping the line count) and the `!!opencv-matrix` tag
// (a tag yaml-cpp reads as any other; it is not required, so ROS-style untagged matrices read
// too). Numbers are parsed strictly (ConfigNode), so OpenCV's "0." and "8.0000000000000000e+02"
// read as written and a file written by WriteCameraYaml reads back to the same bits.
// OpenCV's XML form is refused with a message: camnet's camera files are YAML.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/io/camera_yaml.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void FailFile(const fs::path& path, const std::string& what) {
  throw ConfigError(path.string() + ": " + what);
}

std::string SizeText(long rows, long cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// The file's text as a YAML document: checks it is a regular text file and blanks OpenCV's
// "%YAML:1.0" line (yaml-cpp knows only "%YAML 1.x") so line numbers stay the file's own.
ConfigNode LoadCameraFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) FailFile(path, "cannot open file: it does not exist");
  if (!fs::is_regular_file(path, ec)) FailFile(path, "cannot open file: it is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) FailFile(path, "cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + nul, '\n');
    throw ConfigError(path.string() + ":" + std::to_string(line) +
                      ": a NUL byte (not a text file)");
  }
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) FailFile(path, "file is empty");
  if (text[first] == '<') {
    FailFile(path,
             "an XML file: camera files are read as OpenCV FileStorage YAML (write it from "
             "OpenCV with a .yaml name)");
  }
  if (text.compare(first, 6, "%YAML:") == 0) {
    const std::size_t end = std::min(text.find('\n', first), text.size());
    text.replace(first, end - first, end - first, ' ');
  }
  ConfigNode root = ConfigNode::LoadString(text, path.string());
  root.ExpectMap();
  return root;
}

// An OpenCV matrix (`!!opencv-matrix` with rows, cols, dt, data) or a ROS-style plain map with
// rows, cols and data. Values come back row-major.
Eigen::MatrixXd ReadMatrix(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("must be a matrix (a mapping with rows, cols and data)");
  const int rows = node.Get<int>("rows");
  const int cols = node.Get<int>("cols");
  if (rows <= 0 || cols <= 0) {
    node.Fail("must have positive rows and cols, got " + SizeText(rows, cols));
  }
  // OpenCV's type letters of one channel; "3d" and the like are multi-channel images, which no
  // camera file holds.
  if (const auto dt = node.Optional("dt")) {
    const std::string type = dt->As<std::string>();
    if (type.size() != 1 || std::string("ucwsifdh").find(type[0]) == std::string::npos) {
      dt->Fail("'" + type + "' is not a single-channel OpenCV type (u, c, w, s, i, f, d, h)");
    }
  }
  const ConfigNode data = node["data"];
  if (!data.IsSequence()) data.Fail("must be a sequence of numbers");
  const long count = static_cast<long>(rows) * cols;
  if (static_cast<long>(data.size()) != count) {
    data.Fail("has " + std::to_string(data.size()) + " numbers but the matrix is " +
              SizeText(rows, cols));
  }
  Eigen::MatrixXd m(rows, cols);
  for (long i = 0; i < count; ++i) m(i / cols, i % cols) = data.at(i).As<double>();
  return m;
}

// A 1xN or Nx1 matrix as a vector.
Eigen::VectorXd ReadVector(const ConfigNode& node) {
  const Eigen::MatrixXd m = ReadMatrix(node);
  if (m.rows() != 1 && m.cols() != 1) {
    node.Fail("must be a 1xN or Nx1 matrix, got " + SizeText(m.rows(), m.cols()));
  }
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}

Eigen::Matrix3d ReadCameraMatrix(const ConfigNode& node) {
  const Eigen::MatrixXd m = ReadMatrix(node);
  if (m.rows() != 3 || m.cols() != 3) node.Fail("must be 3x3, got " + SizeText(m.rows(), m.cols()));
  if (m(0, 1) != 0.0 || m(1, 0) != 0.0) {
    std::ostringstream msg;
    msg << "has skew (K[0][1] = " << m(0, 1) << ", K[1][0] = " << m(1, 0)
        << "); the camera model has none";
    node.Fail(msg.str());
  }
  if (m(2, 0) != 0.0 || m(2, 1) != 0.0 || m(2, 2) != 1.0) {
    std::ostringstream msg;
    msg << "last row must be [0, 0, 1], got [" << m(2, 0) << ", " << m(2, 1) << ", " << m(2, 2)
        << "]";
    node.Fail(msg.str());
  }
  return m;
}

// OpenCV's full order is k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]]; this model keeps the
// first five and accepts longer vectors only when the rest are zero.
DistortionVector ReadDistortion(const ConfigNode& node) {
  const Eigen::VectorXd d = ReadVector(node);
  const long n = d.size();
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    node.Fail("must have 4, 5, 8, 12 or 14 coefficients (OpenCV), got " + std::to_string(n));
  }
  static const char* const kExtraNames[] = {"k4", "k5", "k6", "s1", "s2", "s3", "s4", "tx", "ty"};
  for (long i = 5; i < n; ++i) {
    if (d[i] != 0.0) {
      std::ostringstream msg;
      msg << "coefficient " << i << " (" << kExtraNames[i - 5] << ") = " << d[i]
          << ", but the model supports only k1 k2 p1 p2 k3";
      node.Fail(msg.str());
    }
  }
  DistortionVector out = DistortionVector::Zero();
  out.head(std::min<long>(n, 5)) = d.head(std::min<long>(n, 5));
  return out;
}

void CheckDistortionModel(const ConfigNode& root) {
  const auto node = root.Optional("distortion_model");
  if (!node) return;
  const std::string model = node->As<std::string>();
  // ROS names the five-coefficient model plumb_bob, Kalibr radtan; ROS's rational_polynomial is
  // the 8-coefficient one, fine when k4..k6 are zero (ReadDistortion checks).
  if (model != "plumb_bob" && model != "radtan" && model != "rational_polynomial") {
    node->Fail("'" + model +
               "' is not supported (expected plumb_bob, radtan or rational_polynomial)");
  }
}

}  // namespace

CameraCalibrationFile ReadCameraYaml(const fs::path& path) {
  const ConfigNode root = LoadCameraFile(path);

  CameraCalibrationFile file;
  const int width = root.Get<int>("image_width");
  const int height = root.Get<int>("image_height");
  if (width <= 0 || height <= 0) {
    root["image_width"].Fail("image_width and image_height must be positive, got " +
                             SizeText(width, height));
  }
  CheckDistortionModel(root);
  // Sequenced (not two arguments of one call) so errors come in file order, K before D.
  const Eigen::Matrix3d K = ReadCameraMatrix(root["camera_matrix"]);
  const DistortionVector distortion = ReadDistortion(root["distortion_coefficients"]);
  file.camera = CameraModel::FromKD(width, height, K, distortion);
  try {
    file.camera.Validate();
  } catch (const std::invalid_argument& e) {
    root["camera_matrix"].Fail(e.what());
  }

  if (const auto node = root.Optional("intrinsics_std")) {
    const Eigen::VectorXd std_dev = ReadVector(*node);
    if (std_dev.size() != kNumIntrinsics) {
      node->Fail("must have 9 entries (fx fy cx cy k1 k2 p1 p2 k3), got " +
                 std::to_string(std_dev.size()));
    }
    if ((std_dev.array() < 0.0).any()) node->Fail("must be non-negative");
    file.param_std = IntrinsicsVector(std_dev);
  }
  if (const auto node = root.Optional("avg_reprojection_error")) {
    const double rms = node->As<double>();
    if (rms < 0.0) node->Fail("must be non-negative");
    file.rms_px = rms;
  }
  if (const auto node = root.Optional("nframes")) {
    const int n = node->As<int>();
    if (n < 0) node->Fail("must be non-negative");
    file.num_images = n;
  }
  if (const auto node = root.Optional("camera_name")) file.camera_name = node->As<std::string>();
  return file;
}

}  // namespace camnet
