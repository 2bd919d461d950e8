// The five local calibration paths in front of one camera: each ends where it
// started, takes the requested images, and has the geometry its name
// promises (checked on the poses and on the visibility model's verdicts).

#include "camnet/sim/manoeuvre.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "camnet/odometry/odometry_model.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

constexpr double kPi = std::numbers::pi;

struct Fixture {
  TargetModel target = LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  VisibilityModel visibility{target, VisibilityOptions{}};
  WorldCamera camera;
  Pose2 start{3.0, 1.0, 0.4};
  Fixture() {
    camera.id = 4;
    camera.camera = DefaultWebcam();
    // 2.1 m up, 1.5 m to the side of the robot, looking at the target centre.
    camera.T_world_cam =
        LookAtPose(Eigen::Vector3d(3.0 - 1.5 * std::sin(0.4), 1.0 + 1.5 * std::cos(0.4), 2.1),
                   Eigen::Vector3d(3.0, 1.0, 0.49));
  }
};

// The pose after each step, and the poses where images are taken.
struct Walk {
  std::vector<Pose2> poses;
  std::vector<Pose2> image_poses;
  Pose2 end;
};

Walk WalkThrough(const Manoeuvre& m, const Pose2& start) {
  Walk w;
  Pose2 p = start;
  for (const ManoeuvreStep& s : m.steps) {
    p = Compose(p, s.increment);
    w.poses.push_back(p);
    for (int i = 0; i < s.images; ++i) w.image_poses.push_back(p);
  }
  w.end = p;
  return w;
}

void ExpectBackAtStart(const Walk& w, const Pose2& start) {
  EXPECT_NEAR(w.end.x, start.x, 1e-9);
  EXPECT_NEAR(w.end.y, start.y, 1e-9);
  EXPECT_NEAR(WrapAngle(w.end.theta - start.theta), 0.0, 1e-9);
}

std::set<int> PanelsSeen(const Fixture& f, const Pose2& pose, int min_tags) {
  std::vector<int> counts(f.target.panels().size(), 0);
  for (const ProjectedTag& t : f.visibility.Visible(f.camera, Lift(pose))) ++counts[t.panel];
  std::set<int> panels;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] >= min_tags) panels.insert(static_cast<int>(k));
  }
  return panels;
}

TEST(Manoeuvre, NamesRoundTrip) {
  for (LocalPath p :
       {LocalPath::kStationary, LocalPath::kOnePanelTranslation, LocalPath::kMultiPanelTranslation,
        LocalPath::kRotationOnly, LocalPath::kSquare}) {
    EXPECT_EQ(ParseLocalPath(LocalPathName(p)), p);
  }
  EXPECT_THROW(ParseLocalPath("spiral"), std::invalid_argument);
}

TEST(Manoeuvre, RotationTurnsInQuarterStepsAndShowsTwoPanels) {
  const Fixture f;
  const Manoeuvre m =
      PlanManoeuvre(LocalPath::kRotationOnly, f.start, f.camera, f.visibility, ManoeuvreOptions{});
  EXPECT_EQ(m.num_images, 30);
  const Walk w = WalkThrough(m, f.start);
  ExpectBackAtStart(w, f.start);
  ASSERT_EQ(w.image_poses.size(), 30u);
  // Between the first and last step, every step is a pure 90 deg turn.
  for (std::size_t i = 1; i + 1 < m.steps.size(); ++i) {
    EXPECT_NEAR(m.steps[i].increment.theta, kPi / 2, 1e-12);
    EXPECT_NEAR(std::hypot(m.steps[i].increment.x, m.steps[i].increment.y), 0.0, 1e-15);
  }
  for (const Pose2& p : w.image_poses) {
    EXPECT_NEAR(p.x, f.start.x, 1e-12);
    EXPECT_NEAR(p.y, f.start.y, 1e-12);
    EXPECT_GE(PanelsSeen(f, p, 4).size(), 2u);
  }
  // At least two distinct headings (of the four 90 deg stops, those showing two
  // panels within the 70 deg limit: two to four for a camera 47 deg above the target).
  std::set<long> headings;
  for (const Pose2& p : w.image_poses) headings.insert(std::lround(p.theta * 1000));
  EXPECT_GE(headings.size(), 2u);
}

TEST(Manoeuvre, SquareHasEightCentimetreSidesAndQuarterTurns) {
  const Fixture f;
  const Manoeuvre m =
      PlanManoeuvre(LocalPath::kSquare, f.start, f.camera, f.visibility, ManoeuvreOptions{});
  EXPECT_EQ(m.num_images, 30);
  const Walk w = WalkThrough(m, f.start);
  ExpectBackAtStart(w, f.start);
  for (std::size_t i = 1; i + 1 < m.steps.size(); ++i) {
    double dtheta = 0, d = 0;
    TurnAndDistanceFromIncrement(m.steps[i].increment, &dtheta, &d);
    EXPECT_NEAR(dtheta, kPi / 2, 1e-12);
    EXPECT_NEAR(d, 0.08, 1e-12);
  }
  EXPECT_EQ((m.steps.size() - 2) % 4, 0u) << "whole squares only, so the robot ends at the start";
  for (const Pose2& p : w.image_poses) {
    EXPECT_LE(std::hypot(p.x - f.start.x, p.y - f.start.y), 0.08 * std::sqrt(2.0) + 1e-9);
    EXPECT_GE(PanelsSeen(f, p, 4).size(), 2u);
  }
}

TEST(Manoeuvre, OnePanelTranslationSeesOnePlaneOnly) {
  const Fixture f;
  const Manoeuvre m = PlanManoeuvre(LocalPath::kOnePanelTranslation, f.start, f.camera,
                                    f.visibility, ManoeuvreOptions{});
  const Walk w = WalkThrough(m, f.start);
  ExpectBackAtStart(w, f.start);
  ASSERT_EQ(w.image_poses.size(), 30u);
  std::set<int> all_panels;
  for (const Pose2& p : w.image_poses) {
    EXPECT_NEAR(p.theta, w.image_poses.front().theta, 1e-12) << "pure translation";
    const std::set<int> seen = PanelsSeen(f, p, 1);
    EXPECT_EQ(seen.size(), 1u);
    all_panels.insert(seen.begin(), seen.end());
  }
  EXPECT_EQ(all_panels.size(), 1u) << "one panel: all views of one plane (degenerate)";
  // The images spread over the requested span.
  const Pose2& a = w.image_poses.front();
  const Pose2& b = w.image_poses.back();
  EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 0.6, 1e-9);
}

TEST(Manoeuvre, MultiPanelTranslationSeesTwoPanels) {
  const Fixture f;
  const Manoeuvre m = PlanManoeuvre(LocalPath::kMultiPanelTranslation, f.start, f.camera,
                                    f.visibility, ManoeuvreOptions{});
  const Walk w = WalkThrough(m, f.start);
  ExpectBackAtStart(w, f.start);
  ASSERT_EQ(w.image_poses.size(), 30u);
  for (const Pose2& p : w.image_poses) {
    EXPECT_NEAR(p.theta, w.image_poses.front().theta, 1e-12);
    EXPECT_GE(PanelsSeen(f, p, 4).size(), 2u);
  }
}

TEST(Manoeuvre, StationaryTakesEveryImageAtOnePose) {
  const Fixture f;
  ManoeuvreOptions o;
  o.num_images = 12;
  const Manoeuvre m = PlanManoeuvre(LocalPath::kStationary, f.start, f.camera, f.visibility, o);
  EXPECT_EQ(m.num_images, 12);
  const Walk w = WalkThrough(m, f.start);
  ExpectBackAtStart(w, f.start);
  ASSERT_EQ(w.image_poses.size(), 12u);
  for (const Pose2& p : w.image_poses) {
    EXPECT_EQ(p.theta, w.image_poses.front().theta);
    EXPECT_NEAR(p.x, f.start.x, 1e-12);
  }
  EXPECT_GE(PanelsSeen(f, w.image_poses.front(), 4).size(), 2u);
}

// Fig. 8b of the paper: the square accumulates far more odometry uncertainty
// than the other paths. Propagated through the compose Jacobians, the
// endpoint covariance of the square is the largest.
TEST(Manoeuvre, SquareAccumulatesTheMostOdometryCovariance) {
  const Fixture f;
  const OdometryModel model(OdometryNoise{});
  auto end_covariance = [&](LocalPath path) {
    const Manoeuvre m = PlanManoeuvre(path, f.start, f.camera, f.visibility, ManoeuvreOptions{});
    Pose2 pose;
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
    for (const ManoeuvreStep& s : m.steps) {
      const Eigen::Matrix3d Ja = ComposeJacobianLeft(pose, s.increment);
      const Eigen::Matrix3d Jb = ComposeJacobianRight(pose, s.increment);
      P = Ja * P * Ja.transpose() + Jb * model.IncrementCovariance(s.increment) * Jb.transpose();
      pose = Compose(pose, s.increment);
    }
    return P;
  };
  const Eigen::Matrix3d square = end_covariance(LocalPath::kSquare);
  const Eigen::Matrix3d rotation = end_covariance(LocalPath::kRotationOnly);
  const Eigen::Matrix3d translation = end_covariance(LocalPath::kMultiPanelTranslation);
  EXPECT_GT(square(2, 2), 2.0 * rotation(2, 2));
  EXPECT_GT(square(2, 2), 2.0 * translation(2, 2));
  const double square_position = square.topLeftCorner<2, 2>().trace();
  const double rotation_position = rotation.topLeftCorner<2, 2>().trace();
  EXPECT_GT(square_position, rotation_position);
}

TEST(Manoeuvre, CameraThatCannotSeeTheRobotIsAnError) {
  Fixture f;
  f.camera.T_world_cam = LookAtPose(Eigen::Vector3d(30, 30, 2.2), Eigen::Vector3d(31, 31, 0.5));
  EXPECT_THROW(
      PlanManoeuvre(LocalPath::kRotationOnly, f.start, f.camera, f.visibility, ManoeuvreOptions{}),
      std::runtime_error);
}

TEST(Manoeuvre, OptionsAreValidated) {
  ManoeuvreOptions o;
  o.num_images = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = ManoeuvreOptions{};
  o.square_side_m = -0.08;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
