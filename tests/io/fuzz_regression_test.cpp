// Inputs the fuzz targets found (tests/fuzz, docs/reliability.md): each is kept as
// tests/fuzz/corpus/<target>/regression-* (so the fuzz build replays it too) and fed here, as
// its exact bytes, to the same parser in the normal build, which must refuse it with a clear
// error naming the file, never crash or throw something else.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "camnet/config/config_error.h"
#include "camnet/io/camera_yaml.h"
#include "test_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

class FuzzRegression : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("camnet_fuzz_regression_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The regression input copied to `name` in a scratch folder.
  fs::path Input(const std::string& target, const std::string& file, const std::string& name) {
    const fs::path source = testing::SourceDir() / "tests/fuzz/corpus" / target / file;
    EXPECT_TRUE(fs::is_regular_file(source)) << source;
    const fs::path copy = dir_ / name;
    fs::copy_file(source, copy, fs::copy_options::overwrite_existing);
    return copy;
  }

  fs::path dir_;
};

// OpenCV's FileStorage parser threw std::length_error from inside on a NUL byte.
TEST_F(FuzzRegression, CameraYamlWithANulByteIsRefusedWithItsLine) {
  const fs::path file = Input("camera_yaml", "regression-nul-byte", "cam0.yaml");
  try {
    ReadCameraYaml(file);
    ADD_FAILURE() << "read succeeded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":11: a NUL byte (not a text file)");
  }
}

// OpenCV 4.6's FileStorage YAML parser never returned on these two. Camera files are now read
// with yaml-cpp (src/io/camera_yaml_reader.cpp): the first is not YAML (a line of dashes, then
// a bad mapping line); the second is well-formed YAML, a mapping without the camera's keys.
TEST_F(FuzzRegression, CameraYamlThatHangsOpenCvIsRefusedWithItsLine) {
  const fs::path file = Input("camera_yaml", "regression-opencv-hang", "cam0.yaml");
  try {
    ReadCameraYaml(file);
    ADD_FAILURE() << "read succeeded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":2:6: YAML syntax error: illegal map value");
  }
}

TEST_F(FuzzRegression, WellFormedYamlThatHangsOpenCvIsRefusedWithItsKey) {
  const fs::path file = Input("camera_yaml", "regression-opencv-hang-2", "cam0.yaml");
  try {
    ReadCameraYaml(file);
    ADD_FAILURE() << "read succeeded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":1:1: missing key 'image_width'");
  }
}

}  // namespace
}  // namespace camnet
