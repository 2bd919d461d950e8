// Hand-built camera/robot poses that are visible, behind the camera, too far,
// too oblique, occluded by a wall or by the target's own plates.

#include "camnet/world/visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "camnet/geometry/pose2.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TargetModel PaperTarget() {
  return LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
}

// Panel k of the paper target faces azimuth (plate azimuth +- 90 deg), see
// config/target_paper.yaml: panels 0..5 face 90, -90, 190, 10, 310, 130 deg.
Eigen::Vector3d PanelCentre(const TargetModel& target, int panel) {
  return target.panels()[panel].T_robot_panel.translation();
}

// A camera `distance` from the panel centre, horizontally along `azimuth_deg`
// and `height` above it, looking at the panel centre.
WorldCamera CameraAt(const Eigen::Vector3d& look_at, double azimuth_deg, double horizontal,
                   double height) {
  WorldCamera cam;
  cam.camera = DefaultWebcam();
  const Eigen::Vector3d position =
      look_at + Eigen::Vector3d(horizontal * std::cos(azimuth_deg * kDeg),
                                horizontal * std::sin(azimuth_deg * kDeg), height);
  cam.T_world_cam = LookAtPose(position, look_at);
  return cam;
}

std::map<TagVisibility, int> CountByVerdict(const std::vector<ProjectedTag>& tags, int panel) {
  std::map<TagVisibility, int> counts;
  for (const ProjectedTag& t : tags) {
    if (t.panel == panel) ++counts[t.visibility];
  }
  return counts;
}

TEST(Visibility, HeadOnPanelIsFullyVisible) {
  const TargetModel target = PaperTarget();
  const VisibilityModel model(target, VisibilityOptions{});
  const Eigen::Vector3d centre = PanelCentre(target, 1);  // faces -y (azimuth -90)
  const WorldCamera cam = CameraAt(centre, -90, 1.5, 1.0);
  const auto tags = model.ProjectAll(cam, Eigen::Isometry3d::Identity());
  EXPECT_EQ(CountByVerdict(tags, 1)[TagVisibility::kVisible], 9);
  for (const ProjectedTag& t : tags) {
    if (t.panel != 1) continue;
    // Independent truth: range and angle from the geometry of this set-up.
    const Eigen::Vector3d p_tag = target.panels()[1].T_robot_panel *
                                  Eigen::Vector3d(target.FindTag(t.tag_id)->center_panel.x(),
                                                  target.FindTag(t.tag_id)->center_panel.y(), 0);
    const Eigen::Vector3d ray = cam.T_world_cam.translation() - p_tag;
    EXPECT_NEAR(t.range_m, ray.norm(), 1e-12);
    EXPECT_NEAR(std::cos(t.view_angle_rad), -ray.normalized().y(), 1e-12);
    // Near the optical axis at ~1.8 m a 5.5 cm tag is about 790 * 0.055 / 1.8 ~ 24 px wide,
    // foreshortened vertically by cos(33.7 deg): sqrt(area) in [15, 25].
    EXPECT_GT(t.side_px, 15.0);
    EXPECT_LT(t.side_px, 25.0);
  }
  // The back face of the same plate (panel 0, facing +y) is back-facing.
  EXPECT_EQ(CountByVerdict(tags, 0)[TagVisibility::kBackFacing], 9);
}

TEST(Visibility, CameraLookingAwaySeesNothing) {
  const TargetModel target = PaperTarget();
  const VisibilityModel model(target, VisibilityOptions{});
  const Eigen::Vector3d centre = PanelCentre(target, 1);
  WorldCamera cam = CameraAt(centre, -90, 1.5, 1.0);
  // Same position, looking straight away from the robot.
  const Eigen::Vector3d p = cam.T_world_cam.translation();
  cam.T_world_cam = LookAtPose(p, p + (p - centre));
  for (const ProjectedTag& t : model.ProjectAll(cam, Eigen::Isometry3d::Identity())) {
    EXPECT_EQ(t.visibility, TagVisibility::kBehindCamera) << t.tag_id;
  }
}

TEST(Visibility, TagSideThresholdDecidesRange) {
  const TargetModel target = PaperTarget();
  const VisibilityModel model(target, VisibilityOptions{});
  // Look horizontally at the centre tag of panel 1 from in front: its side is
  // fx * s / d, so 15 px is crossed at d = 790 * 0.055 / 15 = 2.897 m.
  const TargetTag& tag = *target.FindTag(target.panels()[1].tag_ids[4]);
  const Eigen::Vector3d c = target.panels()[1].T_robot_panel *
                            Eigen::Vector3d(tag.center_panel.x(), tag.center_panel.y(), 0);
  for (const double d : {2.80, 3.00}) {
    WorldCamera cam;
    cam.camera = DefaultWebcam();
    cam.T_world_cam = LookAtPose(c + Eigen::Vector3d(0, -d, 0), c);
    ProjectedTag centre_tag;
    for (const ProjectedTag& t : model.ProjectAll(cam, Eigen::Isometry3d::Identity())) {
      if (t.tag_id == tag.id) centre_tag = t;
    }
    EXPECT_NEAR(centre_tag.side_px, 790 * 0.055 / d, 0.01) << d;
    EXPECT_EQ(centre_tag.visibility, d < 2.897 ? TagVisibility::kVisible : TagVisibility::kTooSmall)
        << d;
  }
  // Far away (8 m) every front-facing tag is too small.
  WorldCamera far;
  far.camera = DefaultWebcam();
  far.T_world_cam = LookAtPose(c + Eigen::Vector3d(0, -8, 1), c);
  EXPECT_EQ(CountByVerdict(model.ProjectAll(far, Eigen::Isometry3d::Identity()),
                           1)[TagVisibility::kTooSmall],
            9);
}

TEST(Visibility, ObliqueViewIsRejectedBeyondTheLimit) {
  const TargetModel target = PaperTarget();
  const Eigen::Vector3d centre = PanelCentre(target, 1);  // normal -y
  // Horizontal camera at 78 deg from the normal of panel 1 (azimuth -90 + 78).
  WorldCamera cam;
  cam.camera = DefaultWebcam();
  const Eigen::Vector3d pos =
      centre + 2.0 * Eigen::Vector3d(std::cos(-12 * kDeg), std::sin(-12 * kDeg), 0.0);
  cam.T_world_cam = LookAtPose(pos, centre);
  const VisibilityModel strict(target, VisibilityOptions{});
  EXPECT_EQ(CountByVerdict(strict.ProjectAll(cam, Eigen::Isometry3d::Identity()),
                           1)[TagVisibility::kTooOblique],
            9);
  VisibilityOptions lenient;
  lenient.max_view_angle_deg = 85;
  lenient.min_tag_side_px = 0;
  const VisibilityModel loose(target, lenient);
  const auto counts = CountByVerdict(loose.ProjectAll(cam, Eigen::Isometry3d::Identity()), 1);
  EXPECT_EQ(counts.count(TagVisibility::kTooOblique), 0u);
}

TEST(Visibility, OffImageTagsAreOutside) {
  const TargetModel target = PaperTarget();
  const VisibilityModel model(target, VisibilityOptions{});
  const Eigen::Vector3d centre = PanelCentre(target, 1);
  WorldCamera cam = CameraAt(centre, -90, 1.5, 1.0);
  // Aim 1.5 m to the side: the target is out of the 44 deg field of view.
  cam.T_world_cam = LookAtPose(cam.T_world_cam.translation(), centre + Eigen::Vector3d(1.5, 0, 0));
  EXPECT_EQ(CountByVerdict(model.ProjectAll(cam, Eigen::Isometry3d::Identity()),
                           1)[TagVisibility::kOutsideImage],
            9);
}

// A camera at azimuth 70 deg (between the plates at 0 and 100 deg) sees the
// face of the plate at 220 deg that looks toward 130 deg within the angle
// limit (60 deg), but the plate at 100 deg stands in between.
TEST(Visibility, TargetPlatesHideEachOther) {
  const TargetModel target = PaperTarget();
  const VisibilityModel model(target, VisibilityOptions{});
  WorldCamera cam = CameraAt(Eigen::Vector3d(0, 0, 0.49), 70, 1.6, 0.0);
  const auto tags = model.ProjectAll(cam, Eigen::Isometry3d::Identity());
  const auto hidden = CountByVerdict(tags, 5);  // plate 2 (220 deg), face toward 130 deg
  EXPECT_EQ(hidden.count(TagVisibility::kVisible), 0u);
  EXPECT_GT(hidden.count(TagVisibility::kOccludedByTarget), 0u);
  // The two faces bounding the camera's sector are seen.
  EXPECT_GT(CountByVerdict(tags, 0)[TagVisibility::kVisible], 0);  // faces 90 deg
  EXPECT_GT(CountByVerdict(tags, 3)[TagVisibility::kVisible], 0);  // faces 10 deg
}

// A wall: the vertical plane y = y0 (for |x| < 5) blocks every segment crossing it.
class PlaneWall : public Occluder {
 public:
  explicit PlaneWall(double y0) : y0_(y0) {}
  bool Blocks(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    return (a.y() - y0_) * (b.y() - y0_) < 0.0;
  }

 private:
  double y0_;
};

TEST(Visibility, WallsBlockTheLineOfSight) {
  const TargetModel target = PaperTarget();
  const Eigen::Vector3d centre = PanelCentre(target, 1);
  const WorldCamera cam = CameraAt(centre, -90, 1.5, 1.0);
  const VisibilityModel open(target, VisibilityOptions{}, std::make_shared<PlaneWall>(-5.0));
  EXPECT_EQ(CountByVerdict(open.ProjectAll(cam, Eigen::Isometry3d::Identity()),
                           1)[TagVisibility::kVisible],
            9);
  const VisibilityModel walled(target, VisibilityOptions{}, std::make_shared<PlaneWall>(-0.7));
  EXPECT_EQ(CountByVerdict(walled.ProjectAll(cam, Eigen::Isometry3d::Identity()),
                           1)[TagVisibility::kOccludedByWall],
            9);
}

TEST(Visibility, MovingTheRobotMovesTheView) {
  // The same relative geometry, with robot and camera both moved and turned:
  // the verdicts and pixels do not change.
  const TargetModel target = PaperTarget();
  const VisibilityModel model(target, VisibilityOptions{});
  const WorldCamera cam = CameraAt(PanelCentre(target, 1), -60, 1.6, 1.1);
  const Eigen::Isometry3d T_world_robot = Lift(Pose2{3.0, -2.0, 0.7});
  WorldCamera moved = cam;
  moved.T_world_cam = T_world_robot * cam.T_world_cam;
  const auto a = model.ProjectAll(cam, Eigen::Isometry3d::Identity());
  const auto b = model.ProjectAll(moved, T_world_robot);
  ASSERT_EQ(a.size(), b.size());
  int visible = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].visibility, b[i].visibility);
    if (a[i].visibility != TagVisibility::kVisible) continue;
    ++visible;
    for (int k = 0; k < 4; ++k) EXPECT_LT((a[i].corners[k] - b[i].corners[k]).norm(), 1e-9);
  }
  EXPECT_GT(visible, 9);
}

TEST(Visibility, OptionsAreValidated) {
  VisibilityOptions o;
  o.max_view_angle_deg = 95;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = VisibilityOptions{};
  o.min_tag_side_px = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
