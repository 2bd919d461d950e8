// OpenCV FileStorage camera files. OpenCV writes them (so its own readers and the calibration
// sample's format are matched byte for byte); reading walks the FileNode tree by hand instead of
// `node >> cv::Mat`, so a bad file gets a message naming the key rather than an OpenCV assertion,
// and ROS-style untagged matrices are accepted too.

#include "camnet/io/camera_yaml.h"

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "camnet/config/config_node.h"
#include "camnet/io/atomic_file.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDistortionModel = "plumb_bob";

// ---------------------------------------------------------------- reading

class CameraFileReader {
 public:
  explicit CameraFileReader(fs::path path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw ConfigError(path_.string() + ": " + what);
  }

  cv::FileNode Open() {
    std::error_code ec;
    if (!fs::exists(path_, ec)) Fail("cannot open file: it does not exist");
    if (!fs::is_regular_file(path_, ec)) Fail("cannot open file: it is not a regular file");
    std::ifstream in(path_, std::ios::binary);
    if (!in) Fail("cannot open file for reading");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    // OpenCV 4.6's FileStorage parser reads a memory buffer partly as a C string: a NUL byte
    // makes it throw std::length_error from deep inside (found by fuzzing, tests/fuzz). A YAML
    // file never holds one, so it is refused here with its line.
    if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
      const auto line = 1 + std::count(text.begin(), text.begin() + nul, '\n');
      throw ConfigError(path_.string() + ":" + std::to_string(line) +
                        ": a NUL byte (not a text file)");
    }
    // OpenCV recognises YAML only by its %YAML directive, which ROS camera_info files omit; XML
    // ('<') and JSON ('{') are recognised by their first character and left alone.
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) Fail("file is empty");
    int added_lines = 0;
    if (text[first] != '%' && text[first] != '<' && text[first] != '{') {
      text = "%YAML:1.0\n" + text;
      added_lines = 1;
    }
    if (text[first] != '<' && text[first] != '{') CheckYamlSyntax(text, added_lines);
    try {
      storage_.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    } catch (const cv::Exception& e) {
      FailParse(e, added_lines);
    } catch (const std::exception& e) {
      Fail(std::string("not a valid OpenCV FileStorage file (") + e.what() + ")");
    }
    if (!storage_.isOpened()) Fail("cannot parse file as OpenCV FileStorage YAML");
    const cv::FileNode root = storage_.root();
    if (root.empty() || root.isNone()) Fail("file is empty");
    if (!root.isMap()) Fail("expected a mapping of keys at the top level");
    return root;
  }

  // OpenCV 4.6's FileStorage YAML parser can loop forever on malformed text (found by fuzzing:
  // a line of dashes, then a bad mapping line), so YAML text must first parse with yaml-cpp,
  // which reports the line and column; OpenCV then only reads well-formed YAML. OpenCV's
  // "%YAML:1.0" directive is not YAML 1.2 syntax: it is blanked, keeping the line count.
  void CheckYamlSyntax(std::string text, int added_lines) const {
    if (text.rfind("%YAML:", 0) == 0) text.erase(0, text.find('\n'));
    try {
      YAML::Load(text);
    } catch (const YAML::Exception& e) {
      if (e.mark.is_null()) Fail(e.msg + " (not a valid OpenCV FileStorage file)");
      throw ConfigError(path_.string() + ":" + std::to_string(e.mark.line + 1 - added_lines) +
                        ": " + e.msg + " at column " + std::to_string(e.mark.column + 1) +
                        " (not a valid OpenCV FileStorage file)");
    }
  }

  // OpenCV 4.6 reports parse errors with the function name in `err` and "(<line>): <what>" in
  // `func`; turn that into "file:line: what".
  [[noreturn]] void FailParse(const cv::Exception& e, int added_lines) const {
    int line = 0;
    int consumed = 0;
    if (e.code == cv::Error::StsParseError &&
        std::sscanf(e.func.c_str(), "(%d): %n", &line, &consumed) == 1 && consumed > 0) {
      throw ConfigError(path_.string() + ":" + std::to_string(line - added_lines) + ": " +
                        e.func.substr(consumed) + " (not a valid OpenCV FileStorage file)");
    }
    Fail("not a valid OpenCV FileStorage file (" + e.err + " " + e.func + ")");
  }

  cv::FileNode Require(const cv::FileNode& parent, const std::string& key) const {
    const cv::FileNode node = parent[key];
    if (node.empty() || node.isNone()) Fail("missing key '" + key + "'");
    return node;
  }

  int ReadInt(const cv::FileNode& node, const std::string& key) const {
    if (!node.isInt()) Fail(key + " must be an integer");
    return static_cast<int>(node);
  }

  double ReadNumber(const cv::FileNode& node, const std::string& key) const {
    if (node.isInt()) return static_cast<int>(node);
    if (node.isReal()) return static_cast<double>(node);
    Fail(key + " must be a number");
  }

  // An OpenCV matrix (`!!opencv-matrix` with rows, cols, dt, data) or a ROS-style plain map with
  // rows, cols and data. Values come back row-major.
  Eigen::MatrixXd ReadMatrix(const cv::FileNode& node, const std::string& key) const {
    if (!node.isMap()) Fail(key + " must be a matrix (a mapping with rows, cols and data)");
    const int rows = ReadInt(Require(node, "rows"), key + ".rows");
    const int cols = ReadInt(Require(node, "cols"), key + ".cols");
    if (rows <= 0 || cols <= 0) {
      Fail(key + " must have positive rows and cols, got " + SizeText(rows, cols));
    }
    const cv::FileNode dt = node["dt"];
    if (!dt.empty() && !dt.isNone() && !dt.isString()) Fail(key + ".dt must be a type string");
    const cv::FileNode data = Require(node, "data");
    if (!data.isSeq()) Fail(key + ".data must be a sequence of numbers");
    if (static_cast<long>(data.size()) != static_cast<long>(rows) * cols) {
      Fail(key + ".data has " + std::to_string(data.size()) + " numbers but the matrix is " +
           SizeText(rows, cols));
    }
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows * cols; ++i) {
      m(i / cols, i % cols) = ReadNumber(data[i], key + ".data[" + std::to_string(i) + "]");
    }
    return m;
  }

  // A 1xN or Nx1 matrix as a vector.
  Eigen::VectorXd ReadVector(const cv::FileNode& node, const std::string& key) const {
    const Eigen::MatrixXd m = ReadMatrix(node, key);
    if (m.rows() != 1 && m.cols() != 1) {
      Fail(key + " must be a 1xN or Nx1 matrix, got " +
           SizeText(static_cast<int>(m.rows()), static_cast<int>(m.cols())));
    }
    return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
  }

  static std::string SizeText(int rows, int cols) {
    return std::to_string(rows) + "x" + std::to_string(cols);
  }

 private:
  fs::path path_;
  cv::FileStorage storage_;
};

Eigen::Matrix3d ReadCameraMatrix(const CameraFileReader& reader, const cv::FileNode& root) {
  const Eigen::MatrixXd m =
      reader.ReadMatrix(reader.Require(root, "camera_matrix"), "camera_matrix");
  if (m.rows() != 3 || m.cols() != 3) {
    reader.Fail("camera_matrix must be 3x3, got " +
                CameraFileReader::SizeText(static_cast<int>(m.rows()), static_cast<int>(m.cols())));
  }
  if (m(0, 1) != 0.0 || m(1, 0) != 0.0) {
    std::ostringstream msg;
    msg << "camera_matrix has skew (K[0][1] = " << m(0, 1) << ", K[1][0] = " << m(1, 0)
        << "); the camera model has none";
    reader.Fail(msg.str());
  }
  if (m(2, 0) != 0.0 || m(2, 1) != 0.0 || m(2, 2) != 1.0) {
    std::ostringstream msg;
    msg << "camera_matrix last row must be [0, 0, 1], got [" << m(2, 0) << ", " << m(2, 1) << ", "
        << m(2, 2) << "]";
    reader.Fail(msg.str());
  }
  return m;
}

// OpenCV's full order is k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]]; this model keeps the
// first five and accepts longer vectors only when the rest are zero.
DistortionVector ReadDistortion(const CameraFileReader& reader, const cv::FileNode& root) {
  const std::string key = "distortion_coefficients";
  const Eigen::VectorXd d = reader.ReadVector(reader.Require(root, key), key);
  const long n = d.size();
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    reader.Fail(key + " must have 4, 5, 8, 12 or 14 coefficients (OpenCV), got " +
                std::to_string(n));
  }
  static const char* const kExtraNames[] = {"k4", "k5", "k6", "s1", "s2", "s3", "s4", "tx", "ty"};
  for (long i = 5; i < n; ++i) {
    if (d[i] != 0.0) {
      std::ostringstream msg;
      msg << key << "[" << i << "] (" << kExtraNames[i - 5] << ") = " << d[i]
          << ", but the model supports only k1 k2 p1 p2 k3";
      reader.Fail(msg.str());
    }
  }
  DistortionVector out = DistortionVector::Zero();
  out.head(std::min<long>(n, 5)) = d.head(std::min<long>(n, 5));
  return out;
}

void CheckDistortionModel(const CameraFileReader& reader, const cv::FileNode& root) {
  const cv::FileNode node = root["distortion_model"];
  if (node.empty() || node.isNone()) return;
  if (!node.isString()) reader.Fail("distortion_model must be a string");
  const std::string model = static_cast<std::string>(node);
  // ROS names the five-coefficient model plumb_bob, Kalibr radtan; ROS's rational_polynomial is
  // the 8-coefficient one, fine when k4..k6 are zero (ReadDistortion checks).
  if (model != "plumb_bob" && model != "radtan" && model != "rational_polynomial") {
    reader.Fail("distortion_model '" + model +
                "' is not supported (expected plumb_bob, radtan or rational_polynomial)");
  }
}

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

CameraCalibrationFile ReadCameraYaml(const fs::path& path) {
  CameraFileReader reader(path);
  const cv::FileNode root = reader.Open();

  CameraCalibrationFile file;
  const int width = reader.ReadInt(reader.Require(root, "image_width"), "image_width");
  const int height = reader.ReadInt(reader.Require(root, "image_height"), "image_height");
  if (width <= 0 || height <= 0) {
    reader.Fail("image_width and image_height must be positive, got " +
                CameraFileReader::SizeText(width, height));
  }
  CheckDistortionModel(reader, root);
  // Sequenced (not two arguments of one call) so errors come in file order, K before D.
  const Eigen::Matrix3d K = ReadCameraMatrix(reader, root);
  const DistortionVector distortion = ReadDistortion(reader, root);
  file.camera = CameraModel::FromKD(width, height, K, distortion);
  try {
    file.camera.Validate();
  } catch (const std::invalid_argument& e) {
    reader.Fail(e.what());
  }

  if (const cv::FileNode node = root["intrinsics_std"]; !node.empty() && !node.isNone()) {
    const Eigen::VectorXd std_dev = reader.ReadVector(node, "intrinsics_std");
    if (std_dev.size() != kNumIntrinsics) {
      reader.Fail("intrinsics_std must have 9 entries (fx fy cx cy k1 k2 p1 p2 k3), got " +
                  std::to_string(std_dev.size()));
    }
    if (!std_dev.allFinite() || (std_dev.array() < 0.0).any()) {
      reader.Fail("intrinsics_std must be finite and non-negative");
    }
    file.param_std = IntrinsicsVector(std_dev);
  }
  if (const cv::FileNode node = root["avg_reprojection_error"]; !node.empty() && !node.isNone()) {
    const double rms = reader.ReadNumber(node, "avg_reprojection_error");
    if (!(std::isfinite(rms) && rms >= 0.0)) {
      reader.Fail("avg_reprojection_error must be finite and non-negative");
    }
    file.rms_px = rms;
  }
  if (const cv::FileNode node = root["nframes"]; !node.empty() && !node.isNone()) {
    const int n = reader.ReadInt(node, "nframes");
    if (n < 0) reader.Fail("nframes must be non-negative");
    file.num_images = n;
  }
  if (const cv::FileNode node = root["camera_name"]; !node.empty() && !node.isNone()) {
    if (!node.isString()) reader.Fail("camera_name must be a string");
    file.camera_name = static_cast<std::string>(node);
  }
  return file;
}

}  // namespace camnet
