// The rendered observation path against independent truth: camnet's TagDetector
// (libapriltag plus the re-measured edges) on the rendered pixels, compared with
// CameraModel::Project of the target's true corners and with a ray-cast
// visibility check of every tag. The corner checks include the outward bias
// (along each corner's direction from the tag centre): a tag drawn or detected
// too large cancels in the mean error vector, which is how libapriltag's
// +0.05-0.08 px outward bias here (0.12 px RMS) went unnoticed while only the
// mean and a 0.3 px RMS were checked.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/detection/tag_detector.h"
#include "camnet/sim/renderer.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

constexpr double kPiRender = 3.14159265358979323846;

CameraModel RenderTestCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 790.0, 787.0, 322.4, 238.1, -0.12, 0.06, 4e-4, -3e-4, 0.0;
  return camera;
}

TargetModel RenderPaperTarget() {
  return LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
}

// The camera at `position` (robot frame) looking at `aim`, rolled by `roll` about its axis.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& aim, double roll) {
  const Eigen::Vector3d z = (aim - position).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_robot_cam;
  R_robot_cam << x, y, z;
  Eigen::Isometry3d T_robot_cam = Eigen::Isometry3d::Identity();
  T_robot_cam.linear() = R_robot_cam * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
  T_robot_cam.translation() = position;
  return T_robot_cam.inverse();
}

struct Detection {
  int id;
  std::array<Eigen::Vector2d, 4> corners;  // OpenCV pixels
};

// camnet's TagDetector (libapriltag with its default settings, one thread, the given quad
// decimation, then the re-measured edges of DetectorOptions::subpixel_edges).
class AprilTagDetector {
 public:
  explicit AprilTagDetector(double quad_decimate) : detector_(Options(quad_decimate)) {}

  std::vector<Detection> Detect(const RenderedImage& image) const {
    std::vector<Detection> detections;
    for (const TagDetection& tag : detector_.DetectAll(ViewOf(image))) {
      detections.push_back(Detection{tag.tag_id, tag.corners});
    }
    return detections;
  }

 private:
  static DetectorOptions Options(double quad_decimate) {
    DetectorOptions options;
    options.quad_decimate = quad_decimate;
    return options;
  }
  mutable TagDetector detector_;
};

enum class Visibility { kVisible, kInvisible, kBorderline };

// Ray-cast truth for one tag: facing, viewing angle, inside the image, projected size, and
// whether the plates (panel outlines grown by the plate margin) block the lines of sight to
// its bordered square. Tags that are only partly out of view or partly occluded, nearly
// edge-on or with a projected side below the detector's limit are borderline: the detector
// may go either way.
class VisibilityOracle {
 public:
  VisibilityOracle(const TargetModel& target, const CameraModel& camera,
                   const Eigen::Isometry3d& T_cam_robot, double plate_margin, double min_side_px)
      : target_(target),
        camera_(camera),
        T_cam_robot_(T_cam_robot),
        margin_(plate_margin),
        min_side_px_(min_side_px) {}

  Visibility Classify(const TargetTag& tag) const {
    const TargetPanel& panel = target_.panels()[tag.panel];
    const Eigen::Isometry3d T_cam_panel = T_cam_robot_ * panel.T_robot_panel;
    const Eigen::Vector3d p_tag =
        T_cam_panel * Eigen::Vector3d(tag.center_panel.x(), tag.center_panel.y(), 0.0);
    const double cos_view = -T_cam_panel.linear().col(2).dot(p_tag.normalized());
    if (cos_view <= 0.0) return Visibility::kInvisible;
    // Bordered square (quiet zone included): 10/8 of the black side for tag36h11.
    const double half = 0.5 * tag.size * 10.0 / 8.0;
    std::vector<Eigen::Vector3d> samples;
    for (const double sx : {-1.0, 0.0, 1.0}) {
      for (const double sy : {-1.0, 0.0, 1.0}) {
        samples.push_back(T_cam_panel * Eigen::Vector3d(tag.center_panel.x() + sx * half,
                                                        tag.center_panel.y() + sy * half, 0.0));
      }
    }
    int in_image = 0, in_image_with_margin = 0, unoccluded = 0;
    for (const Eigen::Vector3d& p : samples) {
      Eigen::Vector2d uv;
      if (p.z() > 0.0 && camera_.Project(p, &uv)) {
        in_image += camera_.InImage(uv) ? 1 : 0;
        in_image_with_margin += camera_.InImage(uv, 4.0) ? 1 : 0;
      }
      unoccluded += Occluded(p, tag.panel) ? 0 : 1;
    }
    const int n = static_cast<int>(samples.size());
    if (in_image == 0 || unoccluded == 0) return Visibility::kInvisible;
    if (in_image_with_margin < n || unoccluded < n) return Visibility::kBorderline;
    if (cos_view < std::cos(70.0 * kPiRender / 180.0)) return Visibility::kBorderline;
    if (ShortestSidePx(tag) < min_side_px_) return Visibility::kBorderline;
    return Visibility::kVisible;
  }

  double ShortestSidePx(const TargetTag& tag) const {
    const auto corners = ProjectedCorners(tag);
    double shortest = HUGE_VAL;
    for (int k = 0; k < 4; ++k) {
      shortest = std::min(shortest, (corners[(k + 1) % 4] - corners[k]).norm());
    }
    return shortest;
  }

  std::array<Eigen::Vector2d, 4> ProjectedCorners(const TargetTag& tag) const {
    const auto corners_robot = target_.CornersInRobot(tag.id);
    std::array<Eigen::Vector2d, 4> uv;
    for (int k = 0; k < 4; ++k) {
      EXPECT_TRUE(camera_.Project(T_cam_robot_ * corners_robot[k], &uv[k]));
    }
    return uv;
  }

 private:
  // True if the segment from the camera centre to p_cam crosses another panel's plate.
  bool Occluded(const Eigen::Vector3d& p_cam, int own_panel) const {
    for (const TargetPanel& panel : target_.panels()) {
      if (panel.index == own_panel) continue;
      const Eigen::Isometry3d T_panel_cam = (T_cam_robot_ * panel.T_robot_panel).inverse();
      const Eigen::Vector3d o = T_panel_cam.translation();  // camera centre, panel frame
      const Eigen::Vector3d q = T_panel_cam * p_cam;
      if (std::abs(q.z() - o.z()) < 1e-12) continue;  // segment parallel to the plate
      const double t = o.z() / (o.z() - q.z());
      if (t <= 0.0 || t >= 1.0 - 1e-9) continue;
      const Eigen::Vector3d hit = o + t * (q - o);
      if (std::abs(hit.x()) <= 0.5 * panel.width + margin_ &&
          std::abs(hit.y()) <= 0.5 * panel.height + margin_) {
        return true;
      }
    }
    return false;
  }

  const TargetModel& target_;
  const CameraModel& camera_;
  Eigen::Isometry3d T_cam_robot_;
  double margin_;
  double min_side_px_;
};

// Random poses of the camera around the target, 1.5-2.5 m from the target's axis, above or
// near panel height, aimed near (not exactly at) the target, slightly rolled.
std::vector<Eigen::Isometry3d> RandomPoses(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * kPiRender);
  std::uniform_real_distribution<double> range(1.5, 2.5);
  std::uniform_real_distribution<double> height(-0.2, 0.7);
  std::uniform_real_distribution<double> aim_offset(-0.2, 0.2);
  std::uniform_real_distribution<double> roll(-0.15, 0.15);
  const Eigen::Vector3d centre(0.0, 0.0, 0.35 + 0.5 * 0.2794);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < count; ++i) {
    const double a = azimuth(rng), d = range(rng);
    const Eigen::Vector3d position =
        centre + Eigen::Vector3d(d * std::cos(a), d * std::sin(a), height(rng));
    const Eigen::Vector3d aim =
        centre + Eigen::Vector3d(aim_offset(rng), aim_offset(rng), 0.5 * aim_offset(rng));
    poses.push_back(LookAt(position, aim, roll(rng)));
  }
  return poses;
}

struct AccuracySummary {
  int visible = 0, borderline = 0, invisible = 0, detected_visible = 0;
  double sum_sq = 0.0, max_error = 0.0;
  Eigen::Vector2d sum_error = Eigen::Vector2d::Zero();
  // Along each corner's direction from the tag centre: a tag drawn or detected too large
  // shows here, while it cancels in the mean error vector.
  double sum_outward = 0.0;
  int num_corners = 0;
  double Rms() const { return std::sqrt(sum_sq / std::max(1, num_corners)); }
  Eigen::Vector2d Bias() const { return sum_error / std::max(1, num_corners); }
  double Outward() const { return sum_outward / std::max(1, num_corners); }
};

// How the detector is run and where its decoding limit lies.
struct DetectorSetup {
  double quad_decimate = 1.0;
  double min_side_px = 15.0;  // the design's "about 15 px" with full-resolution quads
};

// Renders every pose, detects, and checks the detected ids against the oracle: every visible
// tag found, no invisible one, no id twice, no id off the target. Corner errors are gathered
// over the tags the oracle calls visible.
AccuracySummary CheckPoses(const Renderer& renderer, const CameraModel& camera,
                           const std::vector<Eigen::Isometry3d>& poses,
                           const DetectorSetup& setup = {}) {
  const TargetModel& target = renderer.target();
  const AprilTagDetector detector(setup.quad_decimate);
  AccuracySummary summary;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SCOPED_TRACE(::testing::Message() << "pose " << i);
    const RenderedImage image = renderer.Render(camera, poses[i], 1000 + i);
    const std::vector<Detection> detections = detector.Detect(image);
    const VisibilityOracle oracle(target, camera, poses[i], renderer.options().plate_margin_m,
                                  setup.min_side_px);
    std::map<int, const Detection*> by_id;
    for (const Detection& d : detections) {
      EXPECT_NE(target.FindTag(d.id), nullptr) << "detected id " << d.id << " is not on the target";
      EXPECT_TRUE(by_id.emplace(d.id, &d).second) << "id " << d.id << " detected twice";
    }
    for (const TargetTag& tag : target.tags()) {
      const bool detected = by_id.count(tag.id) > 0;
      switch (oracle.Classify(tag)) {
        case Visibility::kInvisible:
          ++summary.invisible;
          EXPECT_FALSE(detected) << "tag " << tag.id << " is hidden but was detected";
          break;
        case Visibility::kBorderline:
          ++summary.borderline;
          break;
        case Visibility::kVisible: {
          ++summary.visible;
          EXPECT_TRUE(detected) << "tag " << tag.id << " is visible (" << oracle.ShortestSidePx(tag)
                                << " px) but was not detected";
          if (!detected) break;
          ++summary.detected_visible;
          const auto truth = oracle.ProjectedCorners(tag);
          const Eigen::Vector2d centre = 0.25 * (truth[0] + truth[1] + truth[2] + truth[3]);
          for (int k = 0; k < 4; ++k) {
            const Eigen::Vector2d error = by_id[tag.id]->corners[k] - truth[k];
            summary.sum_sq += error.squaredNorm();
            summary.sum_error += error;
            summary.sum_outward += error.dot((truth[k] - centre).normalized());
            summary.max_error = std::max(summary.max_error, error.norm());
            ++summary.num_corners;
          }
          break;
        }
      }
    }
  }
  return summary;
}

RenderOptions CleanOptions() {
  RenderOptions options;
  options.noise_sigma = 0.0;
  return options;
}

void Report(const char* what, const AccuracySummary& s) {
  std::cout << what << ": " << s.visible << " visible tags (" << s.detected_visible
            << " detected), " << s.borderline << " borderline, " << s.invisible
            << " hidden; corner RMS " << s.Rms() << " px, max " << s.max_error << " px, bias ("
            << s.Bias().x() << ", " << s.Bias().y() << ") px, outward " << s.Outward()
            << " px over " << s.num_corners << " corners\n";
}

TEST(RendererDetection, CleanRendersGiveExactlyTheVisibleTagsWithSubPixelCorners) {
  const Renderer renderer(RenderPaperTarget(), CleanOptions());
  const AccuracySummary summary = CheckPoses(renderer, RenderTestCamera(), RandomPoses(16, 7));
  Report("clean, distorted camera", summary);
  // The poses must exercise the check: most of the target's two facing panels per view.
  EXPECT_GE(summary.visible, 16 * 8);
  EXPECT_LE(summary.Rms(), 0.2);
  EXPECT_LE(summary.max_error, 1.0);
  // A pixel-convention slip (0.5 px) or a flipped texture would show as a bias; tags drawn or
  // detected too large (libapriltag's refine_edges alone gave +0.05-0.15 px) as an outward one.
  EXPECT_LE(summary.Bias().norm(), 0.05);
  EXPECT_LE(std::abs(summary.Outward()), 0.03);
}

TEST(RendererDetection, WithoutDistortionCornersAreAsAccurate) {
  CameraModel pinhole = RenderTestCamera();
  pinhole.params.tail<5>().setZero();
  const Renderer renderer(RenderPaperTarget(), CleanOptions());
  const AccuracySummary summary = CheckPoses(renderer, pinhole, RandomPoses(8, 11));
  Report("clean, pinhole camera", summary);
  EXPECT_GE(summary.visible, 8 * 8);
  EXPECT_LE(summary.Rms(), 0.2);
  EXPECT_LE(summary.Bias().norm(), 0.05);
  EXPECT_LE(std::abs(summary.Outward()), 0.03);
}

TEST(RendererDetection, DefaultNoiseAndExposureStillGiveTheVisibleTags) {
  const Renderer renderer(RenderPaperTarget(), RenderOptions{});
  const AccuracySummary summary = CheckPoses(renderer, RenderTestCamera(), RandomPoses(8, 13));
  Report("default noise and exposure", summary);
  EXPECT_GE(summary.visible, 8 * 8);
  EXPECT_LE(summary.Rms(), 0.3);
}

TEST(RendererDetection, LibraryDefaultDecimationFindsTagsAbove20Px) {
  // libapriltag's default quad_decimate = 2 searches quads at half resolution: its decoding
  // limit moves up from ~15 px to just under 20 px, and small tags' corners get coarser.
  const Renderer renderer(RenderPaperTarget(), CleanOptions());
  const AccuracySummary summary =
      CheckPoses(renderer, RenderTestCamera(), RandomPoses(16, 7), {2.0, 20.0});
  Report("clean, quad_decimate 2", summary);
  EXPECT_GE(summary.visible, 16 * 5);
  EXPECT_LE(summary.Rms(), 0.3);
}

TEST(RendererDetection, PlatesHideTheTagsBehindThem) {
  // From azimuth -25 deg, in the sector between plates 2 and 0 and close to plate 0: plate 1's
  // cw face (in the sector between plates 0 and 1) faces the camera, but plate 0 stands in
  // front of most of it.
  const TargetModel target = RenderPaperTarget();
  const CameraModel camera = RenderTestCamera();
  const Eigen::Vector3d centre(0.0, 0.0, 0.49);
  const double a = -25.0 * kPiRender / 180.0;
  const Eigen::Isometry3d T_cam_robot =
      LookAt(centre + Eigen::Vector3d(1.8 * std::cos(a), 1.8 * std::sin(a), 0.3), centre, 0.0);
  const Renderer renderer(target, CleanOptions());
  const DetectorSetup setup;
  const VisibilityOracle oracle(target, camera, T_cam_robot, renderer.options().plate_margin_m,
                                setup.min_side_px);
  // Precondition: some tags face the camera, yet the oracle says a plate hides them entirely.
  int hidden_facing = 0;
  for (const TargetTag& tag : target.tags()) {
    const Eigen::Isometry3d T_cam_panel = T_cam_robot * target.panels()[tag.panel].T_robot_panel;
    const bool facing = T_cam_panel.linear().col(2).dot(-T_cam_panel.translation()) > 0.0;
    if (facing && oracle.Classify(tag) == Visibility::kInvisible) ++hidden_facing;
  }
  ASSERT_GT(hidden_facing, 0) << "the pose does not put a plate in front of facing tags";
  const AccuracySummary summary = CheckPoses(renderer, camera, {T_cam_robot}, setup);
  Report("occlusion pose", summary);
  std::cout << "  facing tags hidden by a plate: " << hidden_facing << "\n";
  EXPECT_GT(summary.visible, 0);
}

TEST(RendererDetection, TargetBehindTheCameraShowsNoTags) {
  const Renderer renderer(RenderPaperTarget(), CleanOptions());
  const Eigen::Vector3d centre(0.0, 0.0, 0.49);
  // Camera 2 m in front of the target, looking away from it.
  const Eigen::Isometry3d T_cam_robot =
      LookAt(centre + Eigen::Vector3d(2.0, 0.0, 0.0), centre + Eigen::Vector3d(4.0, 0.0, 0.0), 0.0);
  const AprilTagDetector detector(1.0);
  EXPECT_TRUE(detector.Detect(renderer.Render(RenderTestCamera(), T_cam_robot, 1)).empty());
}

}  // namespace
}  // namespace camnet
