// Writing a dataset and reading it back gives the same values bit for bit,
// and writing the same data twice gives the same bytes.

#include <gtest/gtest.h>

#include <cstring>

#include "camnet/io/csv_format.h"
#include "camnet/io/dataset.h"
#include "dataset_test_util.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::MakeSyntheticDataset;
using testing::ReadText;
using testing::WriteWithImages;

// Bitwise equality, so -0.0 vs 0.0 and the last ulp both count.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSamePose(const Pose2& a, const Pose2& b) {
  EXPECT_TRUE(SameBits(a.x, b.x)) << a.x << " vs " << b.x;
  EXPECT_TRUE(SameBits(a.y, b.y)) << a.y << " vs " << b.y;
  EXPECT_TRUE(SameBits(a.theta, b.theta)) << a.theta << " vs " << b.theta;
}

TEST(DatasetRoundTrip, EveryFieldSurvivesExactly) {
  const Dataset in = MakeSyntheticDataset(42);
  const fs::path dir = FreshDir("roundtrip");
  WriteWithImages(dir, in);
  const Dataset out = ReadDataset(dir);

  EXPECT_EQ(out.name, in.name);
  EXPECT_EQ(out.version, 1);
  EXPECT_EQ(out.target_config, dir / "target.yaml");
  EXPECT_EQ(ReadText(out.target_config), ReadText(in.target_config));
  ExpectSamePose(out.initial_pose, in.initial_pose);
  EXPECT_TRUE(SameBits(out.odometry_noise.k_d, in.odometry_noise.k_d));
  EXPECT_TRUE(SameBits(out.odometry_noise.k_r, in.odometry_noise.k_r));
  EXPECT_TRUE(SameBits(out.odometry_noise.k_drift, in.odometry_noise.k_drift));
  EXPECT_TRUE(SameBits(out.pixel_sigma, in.pixel_sigma));
  EXPECT_EQ(out.cameras, in.cameras);

  ASSERT_EQ(out.odometry.size(), in.odometry.size());
  for (std::size_t i = 0; i < in.odometry.size(); ++i) {
    EXPECT_EQ(out.odometry[i].t_ns, in.odometry[i].t_ns);
    ExpectSamePose(out.odometry[i].increment, in.odometry[i].increment);
  }
  EXPECT_TRUE(std::signbit(out.odometry[3].increment.y)) << "negative zero survives";

  ASSERT_EQ(out.images.size(), in.images.size());
  for (const auto& [cam, records] : in.images) {
    ASSERT_EQ(out.images.at(cam).size(), records.size());
    for (std::size_t i = 0; i < records.size(); ++i) {
      EXPECT_EQ(out.images.at(cam)[i].t_ns, records[i].t_ns);
      EXPECT_EQ(out.images.at(cam)[i].file, records[i].file);
    }
  }

  ASSERT_TRUE(out.detections.has_value());
  ASSERT_EQ(out.detections->size(), in.detections->size());
  for (std::size_t i = 0; i < in.detections->size(); ++i) {
    const ImageObservation& a = (*in.detections)[i];
    const ImageObservation& b = (*out.detections)[i];
    EXPECT_EQ(b.cam, a.cam);
    EXPECT_EQ(b.t_ns, a.t_ns);
    ASSERT_EQ(b.tags.size(), a.tags.size());
    for (std::size_t k = 0; k < a.tags.size(); ++k) {
      EXPECT_EQ(b.tags[k].tag_id, a.tags[k].tag_id);
      for (int c = 0; c < 4; ++c) {
        EXPECT_TRUE(SameBits(b.tags[k].corners[c].x(), a.tags[k].corners[c].x()));
        EXPECT_TRUE(SameBits(b.tags[k].corners[c].y(), a.tags[k].corners[c].y()));
      }
    }
  }

  ASSERT_TRUE(out.groundtruth.has_value());
  ASSERT_EQ(out.groundtruth->robot.size(), in.groundtruth->robot.size());
  for (std::size_t i = 0; i < in.groundtruth->robot.size(); ++i) {
    EXPECT_EQ(out.groundtruth->robot[i].t_ns, in.groundtruth->robot[i].t_ns);
    ExpectSamePose(out.groundtruth->robot[i].pose, in.groundtruth->robot[i].pose);
  }
  ASSERT_EQ(out.groundtruth->cameras.size(), in.groundtruth->cameras.size());
  for (std::size_t i = 0; i < in.groundtruth->cameras.size(); ++i) {
    const CameraTruth& a = in.groundtruth->cameras[i];
    const CameraTruth& b = out.groundtruth->cameras[i];
    EXPECT_EQ(b.cam, a.cam);
    EXPECT_EQ(b.camera.width, a.camera.width);
    EXPECT_EQ(b.camera.height, a.camera.height);
    for (int k = 0; k < kNumIntrinsics; ++k) {
      EXPECT_TRUE(SameBits(b.camera.params[k], a.camera.params[k]));
    }
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_TRUE(SameBits(b.T_world_cam.matrix()(r, c), a.T_world_cam.matrix()(r, c)));
      }
    }
  }

  ASSERT_EQ(out.calibration.size(), in.calibration.size());
  for (std::size_t i = 0; i < in.calibration.size(); ++i) {
    EXPECT_EQ(out.calibration[i].cam, in.calibration[i].cam);
    EXPECT_EQ(out.calibration[i].manoeuvre, in.calibration[i].manoeuvre);
    EXPECT_EQ(out.calibration[i].t_begin_ns, in.calibration[i].t_begin_ns);
    EXPECT_EQ(out.calibration[i].t_end_ns, in.calibration[i].t_end_ns);
  }
}

TEST(DatasetRoundTrip, RewritingWhatWasReadGivesTheSameBytes) {
  const fs::path a = FreshDir("bytes_a");
  const fs::path b = FreshDir("bytes_b");
  WriteWithImages(a, MakeSyntheticDataset(7));
  WriteWithImages(b, ReadDataset(a));
  for (const char* file :
       {"dataset.yaml", "target.yaml", "odometry.csv", "detections.csv", "cam0/data.csv",
        "cam3/data.csv", "cam7/data.csv", "groundtruth/robot.csv", "groundtruth/robot.tum",
        "groundtruth/cameras.yaml"}) {
    EXPECT_EQ(ReadText(a / file), ReadText(b / file)) << file;
  }
}

// The identity is the data a run reads: the same bytes elsewhere give the same identity, another
// odometry or image list another one, and the ground truth (what runs are scored against)
// none of it.
TEST(DatasetIdentity, FollowsTheDataNotTheFolderOrTheGroundTruth) {
  const fs::path a = FreshDir("identity_a");
  const fs::path b = FreshDir("identity_b");
  WriteWithImages(a, MakeSyntheticDataset(7));
  WriteWithImages(b, ReadDataset(a));
  const std::string id = ReadDataset(a).id;
  EXPECT_EQ(id.rfind("fnv1a64:", 0), 0u) << id;
  EXPECT_EQ(id.size(), 8u + 16u);
  EXPECT_EQ(ReadDataset(b).id, id);
  // Ground truth moved by a metre: the same identity.
  Dataset moved_truth = ReadDataset(a);
  for (StampedPose2& p : moved_truth.groundtruth->robot) p.pose.x += 1.0;
  const fs::path c = FreshDir("identity_c");
  WriteWithImages(c, moved_truth);
  EXPECT_EQ(ReadDataset(c).id, id);
  // Another odometry: another identity.
  Dataset other = ReadDataset(a);
  other.odometry.back().increment.x += 1e-9;
  const fs::path d = FreshDir("identity_d");
  WriteWithImages(d, other);
  EXPECT_NE(ReadDataset(d).id, id);
  for (const fs::path& dir : {a, b, c, d}) fs::remove_all(dir);
}

TEST(DatasetRoundTrip, OptionalPartsMayBeAbsent) {
  Dataset in = MakeSyntheticDataset(3);
  in.detections.reset();
  in.groundtruth.reset();
  in.images.clear();
  in.calibration.clear();
  const fs::path dir = FreshDir("minimal");
  WriteDataset(dir, in);
  EXPECT_FALSE(fs::exists(dir / "detections.csv"));
  const Dataset out = ReadDataset(dir);
  EXPECT_FALSE(out.detections.has_value());
  EXPECT_FALSE(out.groundtruth.has_value());
  EXPECT_TRUE(out.images.empty());
  EXPECT_TRUE(out.calibration.empty());
  EXPECT_EQ(out.odometry.size(), in.odometry.size());
}

// The TUM copy is what evo reads: it must describe the same poses, with exact
// times, and the reader falls back to it when robot.csv is absent.
TEST(DatasetRoundTrip, TumTrajectoryMatchesTheExactOne) {
  const Dataset in = MakeSyntheticDataset(11);
  const fs::path dir = FreshDir("tum");
  WriteWithImages(dir, in);
  fs::remove(dir / "groundtruth" / "robot.csv");
  const Dataset out = ReadDataset(dir);
  ASSERT_EQ(out.groundtruth->robot.size(), in.groundtruth->robot.size());
  for (std::size_t i = 0; i < in.groundtruth->robot.size(); ++i) {
    const StampedPose2& a = in.groundtruth->robot[i];
    const StampedPose2& b = out.groundtruth->robot[i];
    EXPECT_EQ(b.t_ns, a.t_ns);
    EXPECT_TRUE(SameBits(b.pose.x, a.pose.x));
    EXPECT_TRUE(SameBits(b.pose.y, a.pose.y));
    EXPECT_NEAR(WrapAngle(b.pose.theta - a.pose.theta), 0.0, 1e-15);
  }
}

TEST(DetectionsCsv, StandaloneRoundTripKeepsOrder) {
  const Dataset d = MakeSyntheticDataset(5);
  const fs::path dir = FreshDir("detections");
  fs::create_directories(dir);
  WriteDetectionsCsv(dir / "d.csv", *d.detections);
  const auto back = ReadDetectionsCsv(dir / "d.csv");
  ASSERT_EQ(back.size(), d.detections->size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    ASSERT_EQ(back[i].tags.size(), (*d.detections)[i].tags.size());
    for (std::size_t k = 0; k < back[i].tags.size(); ++k) {
      EXPECT_EQ(back[i].tags[k].tag_id, (*d.detections)[i].tags[k].tag_id);
    }
  }
}

TEST(CsvFormat, SecondsAreExactDecimals) {
  EXPECT_EQ(FormatSecondsFromNs(1'500'000'000), "1.500000000");
  EXPECT_EQ(FormatSecondsFromNs(1), "0.000000001");
  EXPECT_EQ(FormatSecondsFromNs(-1), "-0.000000001");
  std::int64_t t = 0;
  ASSERT_TRUE(ParseSecondsToNs("12.5", &t));
  EXPECT_EQ(t, 12'500'000'000);
  ASSERT_TRUE(ParseSecondsToNs("1403636579.763555584", &t));
  EXPECT_EQ(t, 1'403'636'579'763'555'584);
  EXPECT_FALSE(ParseSecondsToNs("1.0000000001", &t));
  EXPECT_FALSE(ParseSecondsToNs("1e3", &t));
  EXPECT_FALSE(ParseSecondsToNs("", &t));
}

TEST(CsvFormat, DoublesAreShortestRoundTrip) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-0.0), "-0");
  for (double v : {0.1 + 0.2, 1.0 / 3.0, 6.02214076e23, 4.9e-324, -123456.789012345678}) {
    double back = 0;
    ASSERT_TRUE(ParseDouble(FormatDouble(v), &back));
    EXPECT_TRUE(SameBits(back, v)) << FormatDouble(v);
  }
  EXPECT_THROW(FormatDouble(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
