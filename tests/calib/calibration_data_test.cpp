// The calibrator's input producers: tag detections grouped by panel with robot-frame points and
// panel plane frames, chessboard corners in OpenCV's order, and the input checks.

#include <gtest/gtest.h>

#include "calib/calib_sim_runs.h"
#include "camnet/calib/calibration_data.h"
#include "camnet/calib/camera_calibrator.h"

namespace camnet {
namespace {

ImageObservation SomeDetections(const TargetModel& target) {
  const testing::ManoeuvreRun run =
      testing::RunManoeuvre(target, LocalPath::kStationary, testing::NearTestCamera(), 1, 0.0, 1);
  return run.observations.at(0);
}

TEST(CalibrationDataTest, TagDetectionsAreGroupedByPanelWithTheirPlaneFrames) {
  const TargetModel target = testing::PaperTarget();
  const ImageObservation observation = SomeDetections(target);
  const CalibrationImage image = MakeTagCalibrationImage(target, observation);
  EXPECT_EQ(image.t_ns, observation.t_ns);
  EXPECT_GE(image.patches.size(), 2u);
  std::size_t points = 0;
  for (const PatchView& patch : image.patches) {
    const TargetPanel& panel = target.panels().at(patch.patch_id);
    EXPECT_TRUE(patch.T_target_patch.isApprox(panel.T_robot_panel));
    EXPECT_NO_THROW(patch.Validate());
    // Each point is a corner of a tag of this panel, at its robot-frame position, and lies on
    // the panel plane at the tag's panel coordinates.
    const std::vector<Eigen::Vector2d> on_plane = patch.PointsOnPlane();
    for (std::size_t k = 0; k < patch.size(); ++k) {
      bool found = false;
      for (const TargetTag& tag : target.tags()) {
        if (tag.panel != patch.patch_id) continue;
        for (int c = 0; c < 4; ++c) {
          if ((target.CornersInRobot(tag.id)[c] - patch.points_target[k]).norm() < 1e-12) {
            found = true;
            EXPECT_LT((tag.corners_panel[c].head<2>() - on_plane[k]).norm(), 1e-12);
          }
        }
      }
      EXPECT_TRUE(found) << "point " << k << " of panel " << patch.patch_id;
    }
    points += patch.size();
  }
  EXPECT_EQ(points, 4 * observation.tags.size());
}

TEST(CalibrationDataTest, UnknownAndDuplicatedTagsAreSkippedAndCounted) {
  const TargetModel target = testing::PaperTarget();
  ImageObservation observation = SomeDetections(target);
  const std::size_t n = observation.tags.size();
  TagObservation foreign = observation.tags[0];
  foreign.tag_id = 400;
  observation.tags.push_back(foreign);
  observation.tags.push_back(observation.tags[0]);  // tag 0's id twice
  int unknown = -1, duplicate = -1;
  const CalibrationImage image = MakeTagCalibrationImage(target, observation, &unknown, &duplicate);
  EXPECT_EQ(unknown, 1);
  EXPECT_EQ(duplicate, 2);
  EXPECT_EQ(image.NumPoints(), 4 * (n - 1));
}

TEST(CalibrationDataTest, CalibrationDataTakesTheFirstImagesOfOneCamera) {
  const TargetModel target = testing::PaperTarget();
  const ImageObservation base = SomeDetections(target);
  std::vector<ImageObservation> observations;
  for (int k = 0; k < 6; ++k) {
    ImageObservation o = base;
    o.cam = k % 2;
    o.t_ns = k;
    if (k == 2) o.tags.resize(1);  // 4 corners: below min_points
    observations.push_back(o);
  }
  const CalibrationData data = MakeTagCalibrationData(target, observations, 0, 640, 480, 1, 8);
  ASSERT_EQ(data.images.size(), 1u);
  EXPECT_EQ(data.images[0].t_ns, 0);
  const CalibrationData all = MakeTagCalibrationData(target, observations, 0, 640, 480, 0, 8);
  ASSERT_EQ(all.images.size(), 2u);  // t = 0, 4 (2 has too few corners)
  EXPECT_EQ(all.images[1].t_ns, 4);
  EXPECT_EQ(all.width, 640);
  EXPECT_EQ(all.height, 480);
}

TEST(CalibrationDataTest, ChessboardPointsFollowOpenCvsOrder) {
  const std::vector<Eigen::Vector3d> points = ChessboardPoints(9, 6, 0.025);
  ASSERT_EQ(points.size(), 54u);
  EXPECT_TRUE(points[0].isZero());
  EXPECT_TRUE(points[1].isApprox(Eigen::Vector3d(0.025, 0.0, 0.0)));
  EXPECT_TRUE(points[9].isApprox(Eigen::Vector3d(0.0, 0.025, 0.0)));
  EXPECT_TRUE(points[53].isApprox(Eigen::Vector3d(8 * 0.025, 5 * 0.025, 0.0)));
  EXPECT_THROW(MakeChessboardCalibrationImage(std::vector<Eigen::Vector2d>(53), 9, 6, 1.0),
               std::invalid_argument);
  EXPECT_THROW(ChessboardPoints(1, 6, 1.0), std::invalid_argument);
}

TEST(CalibrationDataTest, MalformedInputIsRejected) {
  PatchView off_plane;
  off_plane.points_target = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                             Eigen::Vector3d(0, 1, 0.01)};
  off_plane.pixels.resize(3, Eigen::Vector2d::Zero());
  EXPECT_THROW(off_plane.Validate(), std::invalid_argument);
  PatchView mismatched = off_plane;
  mismatched.points_target[2].z() = 0.0;
  mismatched.pixels.pop_back();
  EXPECT_THROW(mismatched.Validate(), std::invalid_argument);

  CalibrationData data;
  EXPECT_THROW(CalibrateCamera(data, {}), std::invalid_argument);  // no image size
  data.width = 640;
  data.height = 480;
  CalibrationOptions bad;
  bad.min_points_per_view = 3;
  EXPECT_THROW(CalibrateCamera(data, bad), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
