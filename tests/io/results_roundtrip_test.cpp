// Mapping results survive a write -> read round trip: times to the nanosecond, camera poses and
// covariances bit for bit, robot headings to rounding (they pass through a quaternion), and the
// files say which covariance convention they use.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "camnet/io/results.h"
#include "camnet/io/tum.h"
#include "results_test_util.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void ExpectSameMap(const MapEstimate& a, const MapEstimate& b, bool with_intrinsics) {
  EXPECT_EQ(a.source, b.source);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].t_ns, b.trajectory[i].t_ns);
    EXPECT_EQ(a.trajectory[i].pose.x, b.trajectory[i].pose.x);
    EXPECT_EQ(a.trajectory[i].pose.y, b.trajectory[i].pose.y);
    EXPECT_NEAR(WrapAngle(a.trajectory[i].pose.theta - b.trajectory[i].pose.theta), 0.0, 1e-14);
  }
  EXPECT_EQ(a.final_robot.t_ns, b.final_robot.t_ns);
  EXPECT_EQ(a.final_robot.pose.x, b.final_robot.pose.x);
  EXPECT_EQ(a.final_robot.pose.theta, b.final_robot.pose.theta);
  EXPECT_EQ(a.final_robot.covariance, b.final_robot.covariance);
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    const CameraPoseEstimate& ca = a.cameras[i];
    const CameraPoseEstimate& cb = b.cameras[i];
    EXPECT_EQ(ca.cam, cb.cam);
    EXPECT_EQ(ca.t_added_ns, cb.t_added_ns);
    EXPECT_EQ(ca.T_world_cam.matrix(), cb.T_world_cam.matrix());
    EXPECT_EQ(ca.covariance, cb.covariance);
    EXPECT_EQ(ca.num_accepted, cb.num_accepted);
    EXPECT_EQ(ca.num_rejected, cb.num_rejected);
    ASSERT_EQ(ca.intrinsics.has_value(), cb.intrinsics.has_value());
    if (with_intrinsics && ca.intrinsics) {
      EXPECT_EQ(ca.intrinsics->camera.width, cb.intrinsics->camera.width);
      EXPECT_TRUE(ca.intrinsics->camera.params.isApprox(cb.intrinsics->camera.params, 1e-14));
      ASSERT_TRUE(cb.intrinsics->param_std.has_value());
      EXPECT_TRUE(ca.intrinsics->param_std->isApprox(*cb.intrinsics->param_std, 1e-14));
      EXPECT_EQ(cb.intrinsics->num_images, 30);
    }
  }
}

TEST(ResultsRoundTrip, EveryPartComesBack) {
  const fs::path dir = testing::FreshResultsDir("every_part");
  const MappingResults written = testing::RandomResults(11);
  WriteMappingResults(dir, written);
  const MappingResults read = ReadMappingResults(dir);

  EXPECT_EQ(read.dataset_name, written.dataset_name);
  ExpectSameMap(written.estimate, read.estimate, true);
  ASSERT_TRUE(read.dead_reckoning.has_value());
  ExpectSameMap(*written.dead_reckoning, *read.dead_reckoning, false);
  ASSERT_EQ(read.innovations.size(), written.innovations.size());
  for (std::size_t i = 0; i < read.innovations.size(); ++i) {
    const InnovationRecord& a = written.innovations[i];
    const InnovationRecord& b = read.innovations[i];
    EXPECT_EQ(a.cam, b.cam);
    EXPECT_EQ(a.t_ns, b.t_ns);
    EXPECT_EQ(a.accepted, b.accepted);
    if (std::isnan(a.chi2)) {
      EXPECT_TRUE(std::isnan(b.chi2));
      EXPECT_TRUE(b.innovation.array().isNaN().all());
    } else {
      EXPECT_EQ(a.chi2, b.chi2);
      EXPECT_EQ(a.innovation, b.innovation);
      EXPECT_EQ(a.whitened_innovation, b.whitened_innovation);
    }
  }
  fs::remove_all(dir);
}

TEST(ResultsRoundTrip, DatasetIdentityAndCameraMovesComeBack) {
  const fs::path dir = testing::FreshResultsDir("identity_moves");
  MappingResults written = testing::RandomResults(7);
  written.dataset_id = "fnv1a64:0123456789abcdef";
  CameraMoveReport move;
  move.cam = 2;
  move.new_cam = 10002;
  move.t_onset_ns = 5'000'000'001;
  move.t_detected_ns = 6'000'000'002;
  move.window = 10;
  move.gated = 7;
  move.median_chi2 = 1234.5678901234567;
  written.camera_moves = {move};
  WriteMappingResults(dir, written);
  const MappingResults read = ReadMappingResults(dir);
  EXPECT_EQ(read.dataset_id, written.dataset_id);
  ASSERT_EQ(read.camera_moves.size(), 1u);
  const CameraMoveReport& r = read.camera_moves[0];
  EXPECT_EQ(r.cam, 2);
  EXPECT_EQ(r.new_cam, 10002);
  EXPECT_EQ(r.t_onset_ns, move.t_onset_ns);
  EXPECT_EQ(r.t_detected_ns, move.t_detected_ns);
  EXPECT_EQ(r.window, 10);
  EXPECT_EQ(r.gated, 7);
  EXPECT_EQ(r.median_chi2, move.median_chi2);
  // A folder without them (written before they existed) reads as "unknown" and "none".
  fs::remove(dir / results_files::kCameraMovesCsv);
  std::string yaml = testing::ReadAll(dir / results_files::kCamerasYaml);
  const std::string line = "dataset_id: \"fnv1a64:0123456789abcdef\"\n";
  ASSERT_NE(yaml.find(line), std::string::npos);
  yaml.erase(yaml.find(line), line.size());
  std::ofstream(dir / results_files::kCamerasYaml) << yaml;
  const MappingResults old = ReadMappingResults(dir);
  EXPECT_EQ(old.dataset_id, "");
  EXPECT_TRUE(old.camera_moves.empty());
  fs::remove_all(dir);
}

TEST(ResultsRoundTrip, FilesStateTheCovarianceConventionAndUseOpenCvIntrinsics) {
  const fs::path dir = testing::FreshResultsDir("convention");
  WriteMappingResults(dir, testing::RandomResults(3));
  const std::string cameras = testing::ReadAll(dir / results_files::kCamerasYaml);
  EXPECT_THAT(cameras, HasSubstr("box-plus tangent"));
  EXPECT_THAT(cameras,
              HasSubstr(std::string("covariance_convention: \"") + kCovarianceConvention + "\""));
  // Camera 2 carries no intrinsics; 0 and 5 do, as OpenCV FileStorage files.
  EXPECT_TRUE(fs::exists(dir / "intrinsics" / "cam0.yaml"));
  EXPECT_FALSE(fs::exists(dir / "intrinsics" / "cam2.yaml"));
  EXPECT_THAT(testing::ReadAll(dir / "intrinsics" / "cam5.yaml"), HasSubstr("camera_matrix"));
  // Atomic writes leave no temporary files behind.
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
  fs::remove_all(dir);
}

TEST(ResultsRoundTrip, DeadReckoningAndInnovationsAreOptional) {
  const fs::path dir = testing::FreshResultsDir("optional");
  MappingResults written = testing::RandomResults(5);
  written.dead_reckoning.reset();
  written.innovations.clear();
  WriteMappingResults(dir, written);
  fs::remove(dir / results_files::kInnovationsCsv);
  const MappingResults read = ReadMappingResults(dir);
  EXPECT_FALSE(read.dead_reckoning.has_value());
  EXPECT_TRUE(read.innovations.empty());
  ExpectSameMap(written.estimate, read.estimate, true);
  fs::remove_all(dir);
}

TEST(TumTrajectory, KeepsNanosecondsAndFollowsTheTumLayout) {
  const fs::path dir = testing::FreshResultsDir("tum");
  fs::create_directories(dir);
  std::vector<StampedPose2> poses = {{1'000'000'007, {1.5, -2.0, 0.5}},
                                     {12'345'678'901, {0.0, 0.0, std::numbers::pi}}};
  WriteTumTrajectory(dir / "t.tum", poses);
  const std::string text = testing::ReadAll(dir / "t.tum");
  EXPECT_THAT(text, HasSubstr("# t x y z qx qy qz qw\n1.000000007 1.5 -2 0 0 0 "));
  EXPECT_THAT(text, HasSubstr("\n12.345678901 0 0 0 0 0 1 "));
  const std::vector<StampedPose2> read = ReadTumTrajectory2D(dir / "t.tum");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].t_ns, 1'000'000'007);
  EXPECT_EQ(read[1].t_ns, 12'345'678'901);
  EXPECT_NEAR(read[0].pose.theta, 0.5, 1e-15);
  EXPECT_NEAR(std::abs(read[1].pose.theta), std::numbers::pi, 1e-15);

  // A full SE(3) pose comes back as the same rotation and translation.
  Pose3 T = Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  WriteTumTrajectory(dir / "t3.tum", std::vector<StampedPose3>{{5, T}});
  const std::vector<StampedPose3> read3 = ReadTumTrajectory(dir / "t3.tum");
  ASSERT_EQ(read3.size(), 1u);
  EXPECT_EQ(read3[0].t_ns, 5);
  EXPECT_TRUE(read3[0].T_world_body.matrix().isApprox(T.matrix(), 1e-15));
  fs::remove_all(dir);
}

TEST(TumTrajectory, ReadsCommentLinesAndWindowsLineEnds) {
  const fs::path dir = testing::FreshResultsDir("tum_comments");
  fs::create_directories(dir);
  testing::WriteAll(dir / "evo.tum",
                    "# written elsewhere\r\n0.5 1 2 0 0 0 0 1\r\n# a comment\n1 1 2 0 0 0 0 1\n");
  const std::vector<StampedPose2> read = ReadTumTrajectory2D(dir / "evo.tum");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].t_ns, 500'000'000);
  EXPECT_EQ(read[1].pose.x, 1.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace camnet
