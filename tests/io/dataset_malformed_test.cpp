// Every malformed or truncated dataset file is refused with ConfigError
// "file:line: what is wrong" naming the file and the line that broke.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "camnet/config/config_node.h"
#include "camnet/io/dataset.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/io/png.h"
#include "dataset_test_util.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using ::testing::HasSubstr;
using testing::MakeSyntheticDataset;
using ::testing::MatchesRegex;
using testing::ReadText;
using testing::WriteText;
using testing::WriteWithImages;

class MalformedDataset : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    WriteWithImages(dir_, MakeSyntheticDataset(1));
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of the ConfigError ReadDataset throws ("" if it does not).
  std::string Error() const {
    try {
      ReadDataset(dir_);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  // Replaces the first occurrence of `from` in `file` by `to`.
  void Edit(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = ReadText(dir_ / file);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in " << file;
    text.replace(at, from.size(), to);
    WriteText(dir_ / file, text);
  }
  // Line n (1-based) of `file`, without its newline.
  std::string Line(const std::string& file, int n) const {
    std::string text = ReadText(dir_ / file);
    std::size_t begin = 0;
    for (int i = 1; i < n; ++i) begin = text.find('\n', begin) + 1;
    return text.substr(begin, text.find('\n', begin) - begin);
  }
  void ReplaceLine(const std::string& file, int n, const std::string& with) {
    Edit(file, Line(file, n) + "\n", with.empty() ? "" : with + "\n");
  }
  fs::path dir_;
};

TEST_F(MalformedDataset, IntactDatasetReads) { EXPECT_EQ(Error(), ""); }

TEST_F(MalformedDataset, OdometryCutMidLine) {
  std::string text = ReadText(dir_ / "odometry.csv");
  text.resize(text.size() - 5);  // cut inside the last row
  WriteText(dir_ / "odometry.csv", text);
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv:51: truncated: last line has no newline"));
}

TEST_F(MalformedDataset, OdometryCutAtLineBoundary) {
  ReplaceLine("odometry.csv", 51, "");
  EXPECT_THAT(Error(),
              MatchesRegex(".*odometry\\.csv:50: truncated: dataset.yaml lists 50 rows, the file "
                           "has 49"));
}

TEST_F(MalformedDataset, OdometryBadNumber) {
  ReplaceLine("odometry.csv", 4, "1200000000,abc,0,0");
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv:4: field 2 \\(dx\\): expected a finite "
                                    "number, got 'abc'"));
}

TEST_F(MalformedDataset, OdometryWrongFieldCount) {
  ReplaceLine("odometry.csv", 7, Line("odometry.csv", 7) + ",1");
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv:7: expected 4 fields, got 5"));
}

TEST_F(MalformedDataset, OdometryTimeGoesBackwards) {
  const std::string row3 = Line("odometry.csv", 3);
  ReplaceLine("odometry.csv", 4, "5," + row3.substr(row3.find(',') + 1));
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv:4: t_ns 5 is not after the previous.*"));
}

TEST_F(MalformedDataset, OdometryWrongHeader) {
  ReplaceLine("odometry.csv", 1, "#t,dx,dy,dtheta");
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv:1: expected the header "
                                    "'#t_ns,dx,dy,dtheta', got '#t,dx,dy,dtheta'"));
}

TEST_F(MalformedDataset, OdometryUnwrappedAngle) {
  ReplaceLine("odometry.csv", 2, Line("odometry.csv", 2).substr(0, 10) + ",0,0,4");
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv:2: dtheta must lie in .*"));
}

TEST_F(MalformedDataset, EmptyLineInsideAFile) {
  ReplaceLine("odometry.csv", 10, Line("odometry.csv", 10) + "\n");
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv:11: empty line"));
}

TEST_F(MalformedDataset, MissingFile) {
  fs::remove(dir_ / "odometry.csv");
  EXPECT_THAT(Error(), MatchesRegex(".*odometry\\.csv: cannot open file"));
}

TEST_F(MalformedDataset, UnknownVersion) {
  Edit("dataset.yaml", "version: 1", "version: 2");
  EXPECT_THAT(
      Error(),
      MatchesRegex(".*dataset\\.yaml:2:10: version: unsupported dataset format version 2.*"));
}

TEST_F(MalformedDataset, UnknownKeyInDatasetYaml) {
  Edit("dataset.yaml", "pixel_sigma:", "pixel_sigmaa: 1\npixel_sigma:");
  EXPECT_THAT(Error(),
              MatchesRegex(".*dataset\\.yaml:[0-9]+:[0-9]+: .*unknown key 'pixel_sigmaa'.*"));
}

TEST_F(MalformedDataset, NegativeNoise) {
  Edit("dataset.yaml", "k_r: 0.1", "k_r: -0.1");
  EXPECT_THAT(Error(),
              MatchesRegex(".*dataset\\.yaml:[0-9]+:[0-9]+: .*k_r must be finite and >= 0.*"));
}

TEST_F(MalformedDataset, TruncatedDatasetYaml) {
  std::string text = ReadText(dir_ / "dataset.yaml");
  WriteText(dir_ / "dataset.yaml", text.substr(0, text.find("contents:")));
  EXPECT_THAT(Error(), MatchesRegex(".*dataset\\.yaml.*missing key 'contents'.*"));
}

TEST_F(MalformedDataset, DetectionMissingCorner) {
  ReplaceLine("detections.csv", 5, "");  // corner 3 of the first tag
  EXPECT_THAT(Error(), MatchesRegex(".*detections\\.csv:4: tag [0-9]+ \\(starting at line 2\\) "
                                    "lacks corner 3"));
}

TEST_F(MalformedDataset, DetectionRepeatedCorner) {
  const std::string row = Line("detections.csv", 3);
  ReplaceLine("detections.csv", 4, row);
  EXPECT_THAT(Error(), MatchesRegex(".*detections\\.csv:4: corner 1 of tag [0-9]+ repeated"));
}

TEST_F(MalformedDataset, DetectionTagNotOnTarget) {
  std::string text = ReadText(dir_ / "detections.csv");
  // The first tag (rows 2..5) becomes id 999 in all four rows.
  for (int n = 2; n <= 5; ++n) {
    std::string row = Line("detections.csv", n);
    const std::size_t a = row.find(',', row.find(',') + 1);
    const std::size_t b = row.find(',', a + 1);
    ReplaceLine("detections.csv", n, row.substr(0, a + 1) + "999" + row.substr(b));
  }
  EXPECT_THAT(Error(), MatchesRegex(".*detections\\.csv:2: tag 999 is not on the target"));
}

TEST_F(MalformedDataset, DetectionUnknownCamera) {
  std::string text = ReadText(dir_ / "detections.csv");
  for (int n = 2; n <= 5; ++n) {
    const std::string row = Line("detections.csv", n);
    // Appended, not "5" + row.substr(...): GCC 12 warns a false -Wrestrict on that.
    std::string moved(1, '5');
    moved.append(row, row.find(','));
    ReplaceLine("detections.csv", n, moved);
  }
  EXPECT_THAT(Error(), MatchesRegex(".*detections\\.csv:2: camera 5 is not in dataset.yaml"));
}

TEST_F(MalformedDataset, DetectionCornerOutOfRange) {
  const std::string row = Line("detections.csv", 2);
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) at = row.find(',', at) + 1;
  ReplaceLine("detections.csv", 2, row.substr(0, at) + "4" + row.substr(row.find(',', at)));
  EXPECT_THAT(Error(), MatchesRegex(".*detections\\.csv:2: corner must be 0..3, got 4"));
}

// Row `n` of detections.csv with its u (field 5) replaced.
std::string WithU(const std::string& row, const std::string& u) {
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k) at = row.find(',', at) + 1;
  return row.substr(0, at) + u + row.substr(row.find(',', at));
}

// The synthetic dataset's images are empty files (no PNG header), so its sizes come from the
// ground truth: 640x480 for every camera, which spans u in [-0.5, 639.5] (OpenCV convention).
TEST_F(MalformedDataset, DetectionCornerOutsideItsImage) {
  const std::string row = Line("detections.csv", 3);  // corner 1 of the first tag, camera 0
  ReplaceLine("detections.csv", 3, WithU(row, "639.5"));
  EXPECT_EQ(Error(), "");  // on the border: inside
  ReplaceLine("detections.csv", 3, WithU(row, "-0.5"));
  EXPECT_EQ(Error(), "");
  ReplaceLine("detections.csv", 3, WithU(row, "639.75"));
  EXPECT_THAT(Error(),
              MatchesRegex(".*detections\\.csv:3: corner 1 of tag [0-9]+ at \\(639\\.75, "
                           "[0-9.]+\\) px lies outside the 640x480 image of camera 0 \\(u in "
                           "\\[-0\\.5, 639\\.5\\], v in \\[-0\\.5, 479\\.5\\]; size from "
                           ".*groundtruth/cameras\\.yaml \\(resolution of camera 0\\)\\)"));
  ReplaceLine("detections.csv", 3, WithU(row, "-0.75"));
  EXPECT_THAT(Error(), HasSubstr("detections.csv:3: corner 1 of tag"));
}

// `camnet calibrate` used to accept 8x8 images with detections at u = 274: the size of a
// camera's images (its first PNG's header) must be the ground truth's, and hold its corners.
TEST_F(MalformedDataset, ImagesOfAnotherSizeThanTheGroundTruth) {
  GrayImage tiny;
  tiny.width = 8;
  tiny.height = 8;
  tiny.pixels.assign(64, 128);
  WritePng(dir_ / "cam0/data/1500000000.png", tiny);
  EXPECT_THAT(Error(), MatchesRegex(".*cam0/data/1500000000\\.png: the image is 8x8 px, but "
                                    ".*groundtruth/cameras\\.yaml gives camera 0 a resolution of "
                                    "640x480: the images and the ground truth do not belong "
                                    "together"));
  Edit("groundtruth/cameras.yaml", "resolution: [640, 480]", "resolution: [8, 8]");
  EXPECT_THAT(Error(), MatchesRegex(".*detections\\.csv:2: corner 0 of tag [0-9]+ at .* px lies "
                                    "outside the 8x8 image of camera 0 .*size from "
                                    ".*cam0/data/1500000000\\.png\\)"));
}

TEST_F(MalformedDataset, ReadDetectionsCsvChecksTheCamerasItIsGivenASizeFor) {
  const fs::path file = dir_ / "detections.csv";
  const std::size_t all = ReadDetectionsCsv(file).size();
  EXPECT_EQ(ReadDetectionsCsv(file, {{42, KnownImageSize{{8, 8}, "nowhere"}}}).size(), all);
  try {
    ReadDetectionsCsv(file, {{3, KnownImageSize{{8, 8}, "--image-size 8x8"}}});
    ADD_FAILURE() << "camera 3's corners lie outside 8x8";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), MatchesRegex(".*detections\\.csv:[0-9]+: corner [0-3] of tag [0-9]+ at "
                                       ".* lies outside the 8x8 image of camera 3 .*size from "
                                       "--image-size 8x8\\)"));
  }
}

TEST_F(MalformedDataset, DetectionsPresentButNotListed) {
  Edit("dataset.yaml", "  detection_rows:", "  # detection_rows:");
  EXPECT_THAT(Error(), HasSubstr("detections.csv: present, but dataset.yaml"));
}

TEST_F(MalformedDataset, ImageFileMissing) {
  fs::remove(dir_ / "cam0" / "data" / "2000000001.png");
  EXPECT_THAT(Error(), MatchesRegex(".*cam0/data\\.csv:3: image '.*2000000001\\.png' does not "
                                    "exist"));
}

TEST_F(MalformedDataset, GroundTruthTumNotPlanar) {
  fs::remove(dir_ / "groundtruth" / "robot.csv");
  const std::string row = Line("groundtruth/robot.tum", 3);
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k) at = row.find(' ', at) + 1;  // at field 5 (qx)
  ReplaceLine("groundtruth/robot.tum", 3,
              row.substr(0, at) + "0.5" + row.substr(row.find(' ', at)));
  EXPECT_THAT(Error(), MatchesRegex(".*robot\\.tum:3: (quaternion is not unit length|not a planar "
                                    "pose.*)"));
}

TEST_F(MalformedDataset, GroundTruthCameraNotARotation) {
  Edit("groundtruth/cameras.yaml", "      - [", "      - [2");
  EXPECT_THAT(
      Error(),
      MatchesRegex(".*cameras\\.yaml:[0-9]+:[0-9]+: .*the rotation block is not a rotation"));
}

TEST_F(MalformedDataset, GroundTruthCameraBadIntrinsics) {
  Edit("groundtruth/cameras.yaml", "    intrinsics: [", "    intrinsics: [-");
  EXPECT_THAT(Error(), MatchesRegex(".*cameras\\.yaml:[0-9]+:[0-9]+: .*fx.*"));
}

TEST_F(MalformedDataset, GroundTruthTruncated) {
  ReplaceLine("groundtruth/robot.csv", 51, "");
  EXPECT_THAT(Error(), MatchesRegex(".*robot\\.csv: truncated: dataset.yaml lists 50 robot poses, "
                                    "the file has 49"));
}

TEST(WriteDataset, RefusesInconsistentData) {
  Dataset d = MakeSyntheticDataset(2);
  const fs::path dir = FreshDir("refuse");
  Dataset backwards = d;
  std::swap(backwards.odometry[1], backwards.odometry[2]);
  EXPECT_THROW(WriteDataset(dir, backwards), std::invalid_argument);
  Dataset unknown_cam = d;
  unknown_cam.detections->front().cam = 99;
  EXPECT_THROW(WriteDataset(dir, unknown_cam), std::invalid_argument);
  Dataset no_target = d;
  no_target.target_config = dir / "does_not_exist.yaml";
  EXPECT_THROW(WriteDataset(dir, no_target), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "dataset.yaml"));
}

}  // namespace
}  // namespace camnet
