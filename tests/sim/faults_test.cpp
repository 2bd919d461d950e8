// The injected faults against their definitions: outliers hit the stated fraction of tags
// (binomial bounds), a wrong id is another tag of the target not in the image, displaced
// corners move by exactly the stated distance; a camera move changes what the camera sees
// from the move on and not before, and the ground truth keeps the pose before it; an image
// gap takes out exactly the images inside it; a clock jump shifts the odometry's stamps only;
// and the `faults:` section is parsed and checked with file:line messages.

#include "camnet/sim/faults.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "camnet/config/config_node.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/sim/simulator.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

TargetModel PaperTarget() {
  return LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
}

// A 1000x1000 px camera, larger than any displacement of these tests.
CameraModel PinholeCamera(int width, int height) {
  Eigen::Matrix3d K;
  K << 800, 0, 0.5 * width, 0, 800, 0.5 * height, 0, 0, 1;
  return CameraModel::FromKD(width, height, K, DistortionVector::Zero());
}
CameraModel BigCamera() { return PinholeCamera(1000, 1000); }

// An image showing the first 10 tags of the target, corners at (id, k).
ImageObservation TenTags() {
  ImageObservation obs;
  const TargetModel target = PaperTarget();
  for (int i = 0; i < 10; ++i) {
    TagObservation t;
    t.tag_id = target.tags()[i].id;
    for (int k = 0; k < 4; ++k) t.corners[k] = Eigen::Vector2d(100.0 + t.tag_id, 10.0 * k);
    obs.tags.push_back(t);
  }
  return obs;
}

TEST(Faults, OutliersHitTheirFractionWithWrongIdsOffTheImageAndCornersAtTheDistance) {
  const TargetModel target = PaperTarget();
  FaultOptions faults;
  faults.wrong_tag_id_fraction = 0.03;
  faults.corrupted_corner_fraction = 0.02;
  faults.corner_displacement_px = 25.0;
  int wrong = 0, displaced = 0, tags = 0;
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    const ImageObservation before = TenTags();
    ImageObservation after = before;
    const int changed = ApplyOutliers(faults, target, BigCamera(), seed, &after);
    ASSERT_EQ(after.tags.size(), before.tags.size());
    std::set<int> ids;
    int counted = 0;
    for (const TagObservation& t : after.tags) {
      EXPECT_TRUE(ids.insert(t.tag_id).second) << "repeated id " << t.tag_id;
      EXPECT_NE(target.FindTag(t.tag_id), nullptr);
      // Its corners tell which tag it came from.
      const int source = static_cast<int>(std::lround(t.corners[0].x() - 100.0));
      const bool same_corners = std::abs(t.corners[1].y() - 10.0) < 1e-9;
      if (t.tag_id != source && same_corners) {
        ++wrong;
        ++counted;
      } else if (!same_corners) {
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2d original(100.0 + t.tag_id, 10.0 * k);
          EXPECT_NEAR((t.corners[k] - original).norm(), 25.0, 1e-9);
        }
        ++displaced;
        ++counted;
      }
    }
    EXPECT_EQ(counted, changed);
    tags += 10;
  }
  // 20000 tags: 600 and 400 expected; +-5 sigma.
  EXPECT_NEAR(wrong, 600, 5 * std::sqrt(600.0));
  EXPECT_NEAR(displaced, 400, 5 * std::sqrt(400.0));
  EXPECT_EQ(tags, 20000);
}

// A detector reports only corners inside its image: a displacement over the border is
// reflected back (same distance), and one larger than the image is clamped into it.
TEST(Faults, DisplacedCornersStayInsideTheImage) {
  const TargetModel target = PaperTarget();
  FaultOptions faults;
  faults.corrupted_corner_fraction = 1.0;
  const CameraModel small = PinholeCamera(64, 48);
  for (const double distance : {20.0, 500.0}) {
    faults.corner_displacement_px = distance;
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
      ImageObservation obs;
      TagObservation t;
      t.tag_id = target.tags()[0].id;
      // Corners on the border and in the corners of the image.
      t.corners = {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(63.5, -0.5),
                   Eigen::Vector2d(63.5, 47.5), Eigen::Vector2d(10.0, 47.5)};
      obs.tags.push_back(t);
      const ImageObservation before = obs;
      ASSERT_EQ(ApplyOutliers(faults, target, small, seed, &obs), 1);
      for (int k = 0; k < 4; ++k) {
        EXPECT_TRUE(small.InImage(obs.tags[0].corners[k])) << obs.tags[0].corners[k].transpose();
        if (distance < 24.0) {
          EXPECT_NEAR((obs.tags[0].corners[k] - before.tags[0].corners[k]).norm(), distance, 1e-9);
        }
      }
    }
  }
}

TEST(Faults, NoFaultsChangeNothing) {
  ImageObservation obs = TenTags();
  EXPECT_EQ(ApplyOutliers(FaultOptions{}, PaperTarget(), BigCamera(), 7, &obs), 0);
  EXPECT_FALSE(FaultOptions{}.Any());
}

std::vector<WorldCamera> CorridorCamera() {
  WorldCamera c;
  c.id = 2;
  c.camera = DefaultWebcam();
  c.T_world_cam = LookAtPose(Eigen::Vector3d(5.0, 1.5, 2.1), Eigen::Vector3d(5.0, 0.0, 0.49));
  return {c};
}

TEST(Faults, AMovedCameraSeesFromItsNewPoseFromTheMoveOnAndTheTruthKeepsTheOld) {
  SimulatorOptions options;
  options.observation.pixel_sigma = 0.0;
  options.observe.max_per_pass = 1000;
  Simulator clean(CorridorCamera(), PaperTarget(), options, Pose2{0, 0, 0}, 1);
  CameraMove move;
  move.cam = 2;
  move.translation_m = Eigen::Vector3d(0.2, 0.0, 0.0);
  options.faults.camera_moves = {move};
  clean.DriveThrough({{5.0, 0.0}});
  clean.Calibrate(2);
  // The move happens at t_s after the start: put it after the calibration.
  options.faults.camera_moves[0].t_s =
      static_cast<double>(clean.time_ns() - kSimulationStartNs) * 1e-9 + 0.5;
  Simulator moved(CorridorCamera(), PaperTarget(), options, Pose2{0, 0, 0}, 1);
  moved.DriveThrough({{5.0, 0.0}});
  moved.Calibrate(2);
  clean.DriveThrough({{10.0, 0.0}});
  moved.DriveThrough({{10.0, 0.0}});
  ASSERT_EQ(moved.applied_moves().size(), 1u);
  const std::int64_t t_move = moved.applied_moves()[0].t_ns;
  EXPECT_NEAR((moved.applied_moves()[0].T_world_cam_after.translation() -
               CorridorCamera()[0].T_world_cam.translation())
                  .norm(),
              0.2, 1e-12);
  std::map<std::int64_t, const ImageObservation*> clean_at;
  for (const ImageObservation& o : clean.observations()) clean_at[o.t_ns] = &o;
  int before = 0, after = 0;
  for (const ImageObservation& b : moved.observations()) {
    const auto it = clean_at.find(b.t_ns);
    if (b.t_ns < t_move) {
      ASSERT_NE(it, clean_at.end());
      ASSERT_EQ(it->second->tags.size(), b.tags.size());
      EXPECT_EQ((it->second->tags.front().corners[0] - b.tags.front().corners[0]).norm(), 0.0);
      ++before;
      continue;
    }
    if (it == clean_at.end()) continue;
    for (const TagObservation& t : b.tags) {
      for (const TagObservation& c : it->second->tags) {
        if (c.tag_id != t.tag_id) continue;
        // 20 cm at about 2.2 m with f = 790 px: about 70 px.
        EXPECT_GT((c.corners[0] - t.corners[0]).norm(), 20.0);
        ++after;
      }
    }
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(after, 0);
  const Dataset d = moved.MakeDataset("m", testing::SourceDir() / "config" / "target_paper.yaml");
  EXPECT_TRUE(d.groundtruth->cameras[0].T_world_cam.isApprox(CorridorCamera()[0].T_world_cam));
}

TEST(Faults, AnImageGapTakesOutTheImagesInsideItAndAClockJumpShiftsOnlyTheOdometry) {
  SimulatorOptions options;
  options.observe.max_per_pass = 1000;
  Simulator clean(CorridorCamera(), PaperTarget(), options, Pose2{0, 0, 0}, 1);
  clean.DriveThrough({{5.0, 0.0}});
  clean.Calibrate(2);
  const double t_calibrated = static_cast<double>(clean.time_ns() - kSimulationStartNs) * 1e-9;
  clean.DriveThrough({{10.0, 0.0}});

  options.faults.image_gaps = {{-1, t_calibrated + 1.0, t_calibrated + 3.0}};
  options.faults.clock_jumps = {{t_calibrated + 2.0, 5.0}};
  Simulator faulty(CorridorCamera(), PaperTarget(), options, Pose2{0, 0, 0}, 1);
  faulty.DriveThrough({{5.0, 0.0}});
  faulty.Calibrate(2);
  faulty.DriveThrough({{10.0, 0.0}});

  int missing = 0;
  std::set<std::int64_t> taken;
  for (const ObservationRequest& r : faulty.images()) taken.insert(r.t_ns);
  for (const ObservationRequest& r : clean.images()) {
    const double t = static_cast<double>(r.t_ns - kSimulationStartNs) * 1e-9;
    const bool inside = t >= t_calibrated + 1.0 && t <= t_calibrated + 3.0;
    EXPECT_EQ(taken.count(r.t_ns), inside ? 0u : 1u) << t;
    missing += inside ? 1 : 0;
  }
  EXPECT_GT(missing, 0);
  ASSERT_EQ(clean.odometry().size(), faulty.odometry().size());
  for (std::size_t i = 0; i < clean.odometry().size(); ++i) {
    const double t = static_cast<double>(clean.odometry()[i].t_ns - kSimulationStartNs) * 1e-9;
    const std::int64_t shift = faulty.odometry()[i].t_ns - clean.odometry()[i].t_ns;
    EXPECT_EQ(shift, t >= t_calibrated + 2.0 ? 5'000'000'000 : 0) << t;
  }
}

TEST(Faults, TheSectionIsParsedAndCheckedWithFileAndLine) {
  std::ifstream in(testing::SourceDir() / "tests/pipeline/small_loop.yaml");
  const std::string base((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto load = [&](const std::string& faults) {
    return LoadScenarioFromString(base + faults, "s.yaml",
                                  testing::SourceDir() / "tests" / "pipeline");
  };
  const Scenario s = load(
      "faults:\n  wrong_tag_id_fraction: 0.01\n  camera_moves: [{cam: 1, t_s: 3, "
      "translation_m: [0.1, 0, 0]}]\n  image_gaps: [{begin_s: 1, end_s: 2}]\n"
      "  clock_jump: {t_s: 4, jump_s: -1}\n");
  EXPECT_DOUBLE_EQ(s.options.faults.wrong_tag_id_fraction, 0.01);
  ASSERT_EQ(s.options.faults.camera_moves.size(), 1u);
  EXPECT_EQ(s.options.faults.camera_moves[0].cam, 1);
  EXPECT_EQ(s.options.faults.image_gaps[0].cam, -1);
  EXPECT_DOUBLE_EQ(s.options.faults.clock_jumps[0].jump_s, -1.0);
  const auto error = [&](const std::string& faults) -> std::string {
    try {
      load(faults);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(error("faults:\n  bogus: 1\n"), ::testing::HasSubstr("unknown key 'bogus'"));
  EXPECT_THAT(error("faults:\n  camera_moves: [{cam: 9, t_s: 1}]\n"),
              ::testing::HasSubstr("camera 9 is not in the world"));
  EXPECT_THAT(error("faults:\n  wrong_tag_id_fraction: 1.5\n"),
              ::testing::HasSubstr("wrong_tag_id_fraction must be in [0, 1]"));
  EXPECT_THAT(error("faults:\n  image_gaps: [{begin_s: 3, end_s: 2}]\n"),
              ::testing::HasSubstr("s.yaml:"));
}

}  // namespace
}  // namespace camnet
