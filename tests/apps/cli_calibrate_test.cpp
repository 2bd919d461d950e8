// `camnet calibrate` end to end: the chessboard form on OpenCV's sample photos against the
// published calibration, the dataset form on a small simulated dataset against its ground
// truth, and what the user sees for bad input: a missing or unreadable file is named with a
// non-zero exit code, and a degenerate dataset is refused without writing anything.
//
// The written files are read back with cv::FileStorage, not camnet's own reader: the point of
// the format is that OpenCV (and ROS) users can load it.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "apps/cli_support.h"
#include "test_support.h"

namespace camnet::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh, empty folder under the system temp dir, removed again at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("camnet_cli_calibrate_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Built piecewise: "'" + s + "'" trips GCC 12's -Wrestrict false positive.
std::string Quoted(const fs::path& path) {
  std::string quoted = "'";
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  cv::Mat std;  // 1x9 intrinsics_std, if written
  double rms = -1.0;
  int width = 0, height = 0;
};

Intrinsics ReadWithOpenCv(const fs::path& file) {
  cv::FileStorage fs(file.string(), cv::FileStorage::READ);
  EXPECT_TRUE(fs.isOpened()) << file;
  Intrinsics out;
  cv::Mat K;
  fs["camera_matrix"] >> K;
  EXPECT_EQ(K.rows, 3);
  EXPECT_EQ(K.cols, 3);
  if (K.rows != 3 || K.cols != 3) return out;
  out.fx = K.at<double>(0, 0);
  out.fy = K.at<double>(1, 1);
  out.cx = K.at<double>(0, 2);
  out.cy = K.at<double>(1, 2);
  fs["intrinsics_std"] >> out.std;
  fs["avg_reprojection_error"] >> out.rms;
  fs["image_width"] >> out.width;
  fs["image_height"] >> out.height;
  return out;
}

// A scenario file next to `dir` with one camera; `manoeuvre` is its calibration path.
fs::path WriteOneCameraScenario(const fs::path& dir, const std::string& manoeuvre) {
  const fs::path file = dir / "scenario.yaml";
  std::ofstream(file) << "name: cli_calibrate\n"
                         "seed: 7\n"
                         "target: "
                      << (fs::path(CAMNET_SOURCE_DIR) / "config" / "target_paper.yaml").string()
                      << "\n"
                         "observation: {pixel_sigma: 0.3}\n"
                         "calibration: {manoeuvre: "
                      << manoeuvre
                      << ", images: 30}\n"
                         "world:\n"
                         "  type: waypoints\n"
                         "camera_defaults:\n"
                         "  resolution: [640, 480]\n"
                         "  intrinsics: [790, 790, 319.5, 239.5]\n"
                         "  distortion: [-0.05, 0.02, 0.0, 0.0, 0.0]\n"
                         "cameras:\n"
                         "  - id: 0\n"
                         "    position: [0.0, 1.0, 1.7]\n"
                         "    look_at: [0.0, 0.0, 0.49]\n"
                         "start: [0.0, 0.0, 0.0]\n"
                         "route:\n"
                         "  laps: 1\n"
                         "  waypoints:\n"
                         "    - [0.5, 0.0]\n";
  return file;
}

TEST(CamnetCalibrateCli, ChessboardPhotosMatchThePublishedCalibration) {
  CAMNET_REQUIRE_SHARED_DATA("opencv_calib");
  const TempDir tmp("chessboard");
  const fs::path out = tmp.path() / "left.yml";
  const CliResult r =
      RunCamnet("calibrate --chessboard 9x6 --square 1 --images " +
                Quoted(shared_data_dir / "opencv_calib" / "left*.jpg") + " --out " + Quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("13 of 13 images with a board"));
  ASSERT_TRUE(fs::exists(out)) << r.output;
  const Intrinsics k = ReadWithOpenCv(out);
  // The tolerances around the published result (opencv_calib/README.txt).
  EXPECT_NEAR(k.fx, 532.85, 0.005 * 532.85);
  EXPECT_NEAR(k.fy, 532.85, 0.005 * 532.85);
  EXPECT_NEAR(k.cx, 342.5, 2.0);
  EXPECT_NEAR(k.cy, 233.9, 2.0);
  EXPECT_GT(k.rms, 0.0);
  EXPECT_LE(k.rms, 0.21);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  ASSERT_EQ(k.std.total(), 9u);
  EXPECT_GT(k.std.at<double>(0), 0.0);
}

TEST(CamnetCalibrateCli, SimulatedDatasetIsCalibratedWithinItsStandardDeviations) {
  const TempDir tmp("dataset");
  const fs::path dataset = tmp.path() / "small_loop";
  const CliResult sim = RunCamnet(
      "simulate --scenario tests/pipeline/small_loop.yaml --quiet --out " + Quoted(dataset));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const fs::path out = tmp.path() / "calib";
  const CliResult r =
      RunCamnet("calibrate --dataset " + Quoted(dataset) + " --out " + Quoted(out) + " --strict");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("3 of 3 cameras calibrated"));
  EXPECT_THAT(r.output, HasSubstr("against the dataset's ground truth"));

  // tests/pipeline/small_loop.yaml: camera 0 has its own intrinsics, 1 and 2 the defaults.
  const double truth[3][4] = {
      {786.0, 788.5, 322.1, 236.4}, {790.0, 790.0, 319.5, 239.5}, {790.0, 790.0, 319.5, 239.5}};
  for (int cam = 0; cam < 3; ++cam) {
    const fs::path file = out / ("cam" + std::to_string(cam) + ".yaml");
    ASSERT_TRUE(fs::exists(file)) << r.output;
    const Intrinsics k = ReadWithOpenCv(file);
    ASSERT_EQ(k.std.total(), 9u) << file;
    const double values[4] = {k.fx, k.fy, k.cx, k.cy};
    for (int i = 0; i < 4; ++i) {
      const double std = k.std.at<double>(i);
      EXPECT_GT(std, 0.0) << file << " parameter " << i;
      // Within 4 of its own standard deviations. (These cameras, 2.0-2.2 m up and 1.4-1.5 m
      // from the path, get fx to 1-4 % and cy to 5-23 % (1 sigma) from Rotation-only.)
      EXPECT_NEAR(values[i], truth[cam][i], 4.0 * std) << file << " parameter " << i;
    }
    EXPECT_GT(k.rms, 0.2) << file;  // 0.3 px per coordinate: about 0.42 px per corner
    EXPECT_LT(k.rms, 0.6) << file;
  }
}

TEST(CamnetCalibrateCli, DegenerateDatasetIsRefusedAndNothingIsWritten) {
  const TempDir tmp("degenerate");
  const fs::path dataset = tmp.path() / "one_panel";
  const CliResult sim = RunCamnet(
      "simulate --scenario " + Quoted(WriteOneCameraScenario(tmp.path(), "one_panel_translation")) +
      " --quiet --out " + Quoted(dataset));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const fs::path out = tmp.path() / "calib";
  const CliResult r = RunCamnet("calibrate --dataset " + Quoted(dataset) + " --out " + Quoted(out));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("REFUSED"));
  EXPECT_THAT(r.output, HasSubstr("degenerate views"));
  EXPECT_THAT(r.output, HasSubstr("0 of 1 cameras calibrated"));
  EXPECT_FALSE(fs::exists(out / "cam0.yaml"));
  EXPECT_FALSE(fs::exists(out)) << "an output folder was created for nothing";
}

TEST(CamnetCalibrateCli, TheSameCameraWithTheRotationManoeuvreIsCalibrated) {
  // The counterpart of the degenerate case: only the manoeuvre differs.
  const TempDir tmp("rotation");
  const fs::path dataset = tmp.path() / "rotation";
  const CliResult sim =
      RunCamnet("simulate --scenario " + Quoted(WriteOneCameraScenario(tmp.path(), "rotation")) +
                " --quiet --out " + Quoted(dataset));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const fs::path out = tmp.path() / "calib";
  const CliResult r = RunCamnet("calibrate --dataset " + Quoted(dataset) + " --out " + Quoted(out));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1 of 1 cameras calibrated"));
  EXPECT_TRUE(fs::exists(out / "cam0.yaml")) << r.output;
}

TEST(CamnetCalibrateCli, NoMatchingImageIsAnErrorNamingThePattern) {
  const TempDir tmp("missing");
  const fs::path pattern = tmp.path() / "no_such_image*.jpg";
  const fs::path out = tmp.path() / "out.yml";
  const CliResult r =
      RunCamnet("calibrate --chessboard 9x6 --images " + Quoted(pattern) + " --out " + Quoted(out));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr(pattern.string()));
  EXPECT_FALSE(fs::exists(out));
}

TEST(CamnetCalibrateCli, UnreadableImageIsAnErrorNamingTheFile) {
  const TempDir tmp("garbage");
  const fs::path garbage = tmp.path() / "garbage.jpg";
  std::ofstream(garbage) << "this is not a JPEG file\n";
  const fs::path out = tmp.path() / "out.yml";
  const CliResult r =
      RunCamnet("calibrate --chessboard 9x6 --images " + Quoted(garbage) + " --out " + Quoted(out));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("error"));
  EXPECT_THAT(r.output, HasSubstr(garbage.string()));
  EXPECT_FALSE(fs::exists(out));
}

TEST(CamnetCalibrateCli, MissingDatasetIsAnErrorNamingTheFolder) {
  const TempDir tmp("no_dataset");
  const fs::path missing = tmp.path() / "no_such_dataset";
  const fs::path out = tmp.path() / "calib";
  const CliResult r = RunCamnet("calibrate --dataset " + Quoted(missing) + " --out " + Quoted(out));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr(missing.string()));
  EXPECT_FALSE(fs::exists(out));
}

TEST(CamnetCalibrateCli, GarbageDatasetFileIsAnErrorNamingTheFile) {
  const TempDir tmp("bad_dataset");
  const fs::path dataset = tmp.path() / "bad";
  fs::create_directories(dataset);
  std::ofstream(dataset / "dataset.yaml") << "this: [is, not\n  a dataset\n";
  const fs::path out = tmp.path() / "calib";
  const CliResult r = RunCamnet("calibrate --dataset " + Quoted(dataset) + " --out " + Quoted(out));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("error"));
  EXPECT_THAT(r.output, HasSubstr((dataset / "dataset.yaml").string()));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace camnet::testing
