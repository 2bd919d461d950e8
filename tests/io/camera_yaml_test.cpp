// Camera YAML: exact round trip, interoperability with OpenCV's own reader and writer and with
// ROS camera_info files, and errors that name the file and the key.

#include "camnet/io/camera_yaml.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "camera/random_camera.h"
#include "camnet/config/config_node.h"
#include "test_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

class CameraYamlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("camnet_camera_yaml_" + std::to_string(::getpid())) /
           info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path WriteText(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }

  // Reads `path` expecting ConfigError whose message names the file and contains `fragment`.
  static void ExpectReadError(const fs::path& path, const std::string& fragment) {
    try {
      ReadCameraYaml(path);
      ADD_FAILURE() << "read of " << path << " succeeded; expected an error about " << fragment;
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      // "file: what" or, for syntax errors, "file:line: what".
      EXPECT_EQ(msg.rfind(path.string() + ":", 0), 0u) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
  }

  CameraCalibrationFile RandomFile(std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    CameraCalibrationFile file;
    file.camera = testing::RandomCamera(rng);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    IntrinsicsVector std_dev;
    for (int i = 0; i < kNumIntrinsics; ++i)
      std_dev[i] = u01(rng) * std::abs(file.camera.params[i]);
    file.param_std = std_dev;
    file.rms_px = 0.1 + u01(rng);
    file.num_images = 30;
    file.camera_name = "rig_1/cam-3.left";
    return file;
  }

  fs::path dir_;
};

const char kValidHeader[] =
    "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
    "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
    "  data: [800., 0., 320., 0., 790., 240., 0., 0., 1.]\n";

TEST_F(CameraYamlTest, RoundTripIsExact) {
  const CameraCalibrationFile written = RandomFile(43);
  const fs::path path = dir_ / "cam3.yaml";
  WriteCameraYaml(path, written);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));

  const CameraCalibrationFile read = ReadCameraYaml(path);
  EXPECT_EQ(read.camera.width, written.camera.width);
  EXPECT_EQ(read.camera.height, written.camera.height);
  EXPECT_LE((read.camera.params - written.camera.params).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_TRUE(read.param_std.has_value());
  EXPECT_LE((*read.param_std - *written.param_std).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_TRUE(read.rms_px.has_value());
  EXPECT_NEAR(*read.rms_px, *written.rms_px, 1e-12);
  EXPECT_EQ(read.num_images, written.num_images);
  EXPECT_EQ(read.camera_name, written.camera_name);
}

TEST_F(CameraYamlTest, OptionalFieldsStayAbsent) {
  CameraCalibrationFile written = RandomFile(47);
  written.param_std.reset();
  written.rms_px.reset();
  written.num_images.reset();
  written.camera_name.clear();
  const fs::path path = dir_ / "plain.yaml";
  WriteCameraYaml(path, written);
  const CameraCalibrationFile read = ReadCameraYaml(path);
  EXPECT_FALSE(read.param_std.has_value());
  EXPECT_FALSE(read.rms_px.has_value());
  EXPECT_FALSE(read.num_images.has_value());
  EXPECT_TRUE(read.camera_name.empty());
  EXPECT_EQ(read.camera.params, written.camera.params);
}

TEST_F(CameraYamlTest, OpenCvFileStorageReadsOurFile) {
  const CameraCalibrationFile written = RandomFile(53);
  const fs::path path = dir_ / "for_opencv.yaml";
  WriteCameraYaml(path, written);

  cv::FileStorage storage(path.string(), cv::FileStorage::READ);
  ASSERT_TRUE(storage.isOpened());
  EXPECT_EQ(static_cast<int>(storage["image_width"]), written.camera.width);
  EXPECT_EQ(static_cast<int>(storage["image_height"]), written.camera.height);
  cv::Mat K, D, std_dev;
  storage["camera_matrix"] >> K;
  storage["distortion_coefficients"] >> D;
  storage["intrinsics_std"] >> std_dev;
  ASSERT_EQ(K.rows, 3);
  ASSERT_EQ(K.cols, 3);
  ASSERT_EQ(K.type(), CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(K.at<double>(r, c), written.camera.K()(r, c));
  ASSERT_EQ(D.rows, 1);
  ASSERT_EQ(D.cols, 5);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(D.at<double>(0, i), written.camera.Distortion()[i]);
  ASSERT_EQ(std_dev.total(), 9u);
  EXPECT_EQ(static_cast<double>(storage["avg_reprojection_error"]), *written.rms_px);
  EXPECT_EQ(static_cast<int>(storage["nframes"]), 30);
  EXPECT_EQ(static_cast<std::string>(storage["camera_name"]), "rig_1/cam-3.left");
}

TEST_F(CameraYamlTest, ReadsTheOpenCvCalibrationSampleOutput) {
  // Upstream samples/data/left_intrinsics.yml: 5x1 distortion, many keys we do not use.
  CAMNET_REQUIRE_SHARED_DATA("opencv_calib/left_intrinsics.yml");
  const CameraCalibrationFile file =
      ReadCameraYaml(shared_data_dir / "opencv_calib" / "left_intrinsics.yml");
  // Reference values as published in the data folder's README.
  EXPECT_EQ(file.camera.width, 640);
  EXPECT_EQ(file.camera.height, 480);
  EXPECT_NEAR(file.camera.fx(), 535.91573396, 1e-8);
  EXPECT_NEAR(file.camera.fy(), 535.91573396, 1e-8);
  EXPECT_NEAR(file.camera.cx(), 342.28315473, 1e-8);
  EXPECT_NEAR(file.camera.cy(), 235.57082910, 1e-8);
  EXPECT_NEAR(file.camera.params[kIndexK1], -0.266372609, 1e-9);
  EXPECT_NEAR(file.camera.params[kIndexK3], 0.238391531, 1e-9);
  EXPECT_NEAR(file.camera.params[kIndexP2], -0.000281221004, 1e-12);
  ASSERT_TRUE(file.rms_px.has_value());
  EXPECT_NEAR(*file.rms_px, 0.39259, 1e-5);
  EXPECT_EQ(file.num_images, 13);
  EXPECT_FALSE(file.param_std.has_value());
}

TEST_F(CameraYamlTest, ReadsAFileWrittenByOpenCv) {
  const fs::path path = dir_ / "opencv_written.yml";
  {
    cv::FileStorage storage(path.string(), cv::FileStorage::WRITE);
    storage << "image_width" << 752 << "image_height" << 480;
    storage << "camera_matrix"
            << (cv::Mat_<double>(3, 3) << 458.6, 0, 367.2, 0, 457.3, 248.4, 0, 0, 1);
    // OpenCV's rational model vector with the extra terms zero.
    storage << "distortion_coefficients"
            << (cv::Mat_<double>(8, 1) << -0.28, 0.07, 0.0002, 1.8e-05, 0, 0, 0, 0);
    storage << "calibration_time"
            << "today";
  }
  const CameraCalibrationFile file = ReadCameraYaml(path);
  EXPECT_EQ(file.camera.width, 752);
  EXPECT_EQ(file.camera.fx(), 458.6);
  EXPECT_EQ(file.camera.cy(), 248.4);
  EXPECT_EQ(file.camera.params[kIndexK1], -0.28);
  EXPECT_EQ(file.camera.params[kIndexP2], 1.8e-05);
  EXPECT_EQ(file.camera.params[kIndexK3], 0.0);
}

TEST_F(CameraYamlTest, ReadsRosCameraInfoYaml) {
  // What ROS camera_calibration writes: no %YAML header, untagged matrices.
  const fs::path path = WriteText("ros.yaml",
                                  "image_width: 640\n"
                                  "image_height: 480\n"
                                  "camera_name: narrow_stereo\n"
                                  "camera_matrix:\n"
                                  "  rows: 3\n"
                                  "  cols: 3\n"
                                  "  data: [790.5, 0, 319.5, 0, 791.25, 239.5, 0, 0, 1]\n"
                                  "distortion_model: plumb_bob\n"
                                  "distortion_coefficients:\n"
                                  "  rows: 1\n"
                                  "  cols: 5\n"
                                  "  data: [-0.1, 0.02, 0.001, -0.002, 0]\n"
                                  "rectification_matrix:\n"
                                  "  rows: 3\n"
                                  "  cols: 3\n"
                                  "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n");
  const CameraCalibrationFile file = ReadCameraYaml(path);
  EXPECT_EQ(file.camera_name, "narrow_stereo");
  EXPECT_EQ(file.camera.fy(), 791.25);
  EXPECT_EQ(file.camera.cx(), 319.5);
  EXPECT_EQ(file.camera.params[kIndexP1], 0.001);
  EXPECT_EQ(file.camera.params[kIndexP2], -0.002);
}

TEST_F(CameraYamlTest, OverwritesAnExistingFile) {
  const fs::path path = dir_ / "cam.yaml";
  WriteCameraYaml(path, RandomFile(59));
  const CameraCalibrationFile second = RandomFile(61);
  WriteCameraYaml(path, second);
  EXPECT_EQ(ReadCameraYaml(path).camera.params, second.camera.params);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST_F(CameraYamlTest, WriteRejectsBadInput) {
  CameraCalibrationFile file = RandomFile(67);
  file.camera.params[kIndexFx] = -1.0;
  EXPECT_THROW(WriteCameraYaml(dir_ / "bad.yaml", file), std::invalid_argument);
  file = RandomFile(67);
  (*file.param_std)[2] = -0.1;
  EXPECT_THROW(WriteCameraYaml(dir_ / "bad.yaml", file), std::invalid_argument);
  file = RandomFile(67);
  file.camera_name = "cam \"0\"";
  EXPECT_THROW(WriteCameraYaml(dir_ / "bad.yaml", file), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "bad.yaml"));
  EXPECT_THROW(WriteCameraYaml(dir_ / "no_such_dir" / "cam.yaml", RandomFile(71)),
               std::runtime_error);
}

TEST_F(CameraYamlTest, MissingKeysAreNamed) {
  ExpectReadError(WriteText("no_k.yaml",
                            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                            "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n"
                            "  dt: d\n  data: [0., 0., 0., 0., 0.]\n"),
                  "missing key 'camera_matrix'");
  ExpectReadError(WriteText("no_d.yaml", kValidHeader), "missing key 'distortion_coefficients'");
  ExpectReadError(WriteText("no_w.yaml", "%YAML:1.0\n---\nimage_height: 480\n"),
                  "missing key 'image_width'");
  ExpectReadError(dir_ / "does_not_exist.yaml", "does not exist");
}

TEST_F(CameraYamlTest, WrongShapesAndValuesAreNamed) {
  ExpectReadError(WriteText("k34.yaml",
                            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                            "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 4\n  dt: d\n"
                            "  data: [800., 0., 320., 0., 0., 790., 240., 0., 0., 0., 1., 0.]\n"),
                  "camera_matrix: must be 3x3, got 3x4");
  const std::string d3 =
      "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 3\n  dt: d\n"
      "  data: [0.1, 0.01, 0.]\n";
  ExpectReadError(WriteText("d3.yaml", kValidHeader + d3),
                  "distortion_coefficients: must have 4, 5, 8, 12 or 14");
  const std::string d_count =
      "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n"
      "  data: [0.1, 0.01, 0.]\n";
  ExpectReadError(WriteText("d_count.yaml", kValidHeader + d_count),
                  "distortion_coefficients.data: has 3 numbers but the matrix is 1x5");
  const std::string d8 =
      "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 8\n  dt: d\n"
      "  data: [0.1, 0.01, 0., 0., 0., 0.5, 0., 0.]\n";
  ExpectReadError(WriteText("d8.yaml", kValidHeader + d8), "(k4)");
  const std::string d5 =
      "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n"
      "  data: [0.1, 0.01, 0., 0., 0.]\n";
  ExpectReadError(WriteText("std.yaml", kValidHeader + d5 +
                                            "intrinsics_std: !!opencv-matrix\n  rows: 1\n"
                                            "  cols: 4\n  dt: d\n  data: [1., 1., 1., 1.]\n"),
                  "intrinsics_std: must have 9 entries");
  ExpectReadError(WriteText("fisheye.yaml", kValidHeader + d5 + "distortion_model: equidistant\n"),
                  "distortion_model: 'equidistant'");
  ExpectReadError(WriteText("width.yaml", "%YAML:1.0\n---\nimage_width: wide\nimage_height: 480\n"),
                  "image_width: expected an integer, got 'wide'");
  ExpectReadError(WriteText("size.yaml", "%YAML:1.0\n---\nimage_width: 0\nimage_height: 480\n"),
                  "image_width and image_height must be positive");
  ExpectReadError(WriteText("skew.yaml",
                            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                            "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
                            "  data: [800., 2., 320., 0., 790., 240., 0., 0., 1.]\n" +
                                d5),
                  "camera_matrix: has skew");
  ExpectReadError(WriteText("fx.yaml",
                            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                            "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
                            "  data: [-800., 0., 320., 0., 790., 240., 0., 0., 1.]\n" +
                                d5),
                  "fx must be positive");
  ExpectReadError(WriteText("scalar_k.yaml",
                            "%YAML:1.0\n---\nimage_width: 640\n"
                            "image_height: 480\ncamera_matrix: 800\n" +
                                d5),
                  "camera_matrix: must be a matrix");
}

TEST_F(CameraYamlTest, NonYamlIsRejectedWithTheFileAndLine) {
  // The syntax error is on line 4 (OpenCV's "%YAML:1.0" line counts); a file without it must
  // report its own line numbers too.
  const fs::path garbage =
      WriteText("garbage.yaml", "%YAML:1.0\n---\nimage_width: [1, 2\n  ]]: {{\n");
  ExpectReadError(garbage, "YAML syntax error");
  ExpectReadError(garbage, "garbage.yaml:4:");
  const fs::path headless = WriteText("headless.yaml", "image_width: 1\n\x01\x02: :\n");
  ExpectReadError(headless, "headless.yaml:2:");
  ExpectReadError(WriteText("empty.yaml", " \n"), "file is empty");
  ExpectReadError(WriteText("header_only.yaml", "%YAML:1.0\n---\n"), "empty document");
  ExpectReadError(WriteText("list.yaml", "%YAML:1.0\n---\n- 1\n- 2\n"), "expected a mapping");
  ExpectReadError(WriteText("cam.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n"),
                  "an XML file");
}

TEST_F(CameraYamlTest, ErrorsNameTheLineColumnAndKey) {
  // A bad number in the middle of a matrix: its own line and column, and its index.
  ExpectReadError(
      WriteText("k_nan.yaml", std::string(kValidHeader) +
                                  "distortion_coefficients: !!opencv-matrix\n"
                                  "  rows: 1\n  cols: 5\n  dt: d\n"
                                  "  data: [0.1, 0.01,\n     zero, 0., 0.]\n"),
      "k_nan.yaml:15:6: distortion_coefficients.data[2]: expected a number, got 'zero'");
  ExpectReadError(WriteText("k_rows.yaml",
                            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                            "camera_matrix: !!opencv-matrix\n  rows: 3\n"
                            "  cols: 3\n  dt: d\n"),
                  "k_rows.yaml:5:16: camera_matrix: missing key 'data'");
  // Multi-channel matrices are images, not camera parameters.
  ExpectReadError(WriteText("k_3d.yaml",
                            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                            "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 1\n  dt: 3d\n"
                            "  data: [800., 0., 320., 0., 790., 240., 0., 0., 1.]\n"),
                  "k_3d.yaml:8:7: camera_matrix.dt: '3d' is not a single-channel OpenCV type");
}

// A file OpenCV's own writer made, with values that need every digit and OpenCV's line
// wrapping of long data sequences: camnet must read exactly what OpenCV's reader reads.
TEST_F(CameraYamlTest, ReadsWhatOpenCvReadsFromItsOwnFiles) {
  for (int trial = 0; trial < 50; ++trial) {
    const CameraCalibrationFile random = RandomFile(1000 + trial);
    const fs::path path = dir_ / ("opencv_" + std::to_string(trial) + ".yml");
    cv::Mat D(1, 14, CV_64F, cv::Scalar(0.0));
    for (int i = 0; i < 5; ++i) D.at<double>(0, i) = random.camera.Distortion()[i];
    cv::Mat K(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K.at<double>(r, c) = random.camera.K()(r, c);
    {
      cv::FileStorage storage(path.string(), cv::FileStorage::WRITE);
      storage << "calibration_time"
              << "now"
              << "nframes" << 17;
      storage << "image_width" << random.camera.width << "image_height" << random.camera.height;
      storage << "flags" << 0 << "camera_matrix" << K << "distortion_coefficients" << D;
      storage << "avg_reprojection_error" << *random.rms_px;
      storage << "per_view_errors" << cv::Mat(1, 17, CV_64F, cv::Scalar(0.25));
    }
    cv::FileStorage reference(path.string(), cv::FileStorage::READ);
    cv::Mat K_ref, D_ref;
    reference["camera_matrix"] >> K_ref;
    reference["distortion_coefficients"] >> D_ref;
    const CameraCalibrationFile read = ReadCameraYaml(path);
    EXPECT_EQ(read.camera.width, static_cast<int>(reference["image_width"]));
    EXPECT_EQ(read.camera.height, static_cast<int>(reference["image_height"]));
    EXPECT_EQ(read.camera.fx(), K_ref.at<double>(0, 0));
    EXPECT_EQ(read.camera.fy(), K_ref.at<double>(1, 1));
    EXPECT_EQ(read.camera.cx(), K_ref.at<double>(0, 2));
    EXPECT_EQ(read.camera.cy(), K_ref.at<double>(1, 2));
    for (int i = 0; i < 5; ++i) EXPECT_EQ(read.camera.Distortion()[i], D_ref.at<double>(0, i));
    EXPECT_EQ(*read.rms_px, static_cast<double>(reference["avg_reprojection_error"]));
    EXPECT_EQ(read.num_images, 17);
  }
}

TEST_F(CameraYamlTest, RoundTripIsBitExactOverManyCameras) {
  for (int trial = 0; trial < 200; ++trial) {
    const CameraCalibrationFile written = RandomFile(5000 + trial);
    const fs::path path = dir_ / "cam.yaml";
    WriteCameraYaml(path, written);
    const CameraCalibrationFile read = ReadCameraYaml(path);
    for (int i = 0; i < kNumIntrinsics; ++i) {
      EXPECT_EQ(read.camera.params[i], written.camera.params[i]) << "trial " << trial << " " << i;
      EXPECT_EQ((*read.param_std)[i], (*written.param_std)[i]) << "trial " << trial << " " << i;
    }
    EXPECT_EQ(*read.rms_px, *written.rms_px);
  }
}

}  // namespace
}  // namespace camnet
