// Where the detected corners' outward bias on rendered images comes from. One tag36h11 tag on
// one panel, seen by a pinhole camera with no blur, noise or exposure change, drawn twice:
//  - by camnet's Renderer;
//  - by an independent exact box filter: every module of the tag (libapriltag's own bitmap),
//    the paper and the background is a convex polygon in the image (the homography of a
//    square), and each pixel is the area-weighted mean of what covers it (polygon clipping,
//    no sampling at all). That is the ideal camera the renderer approximates.
// Both go through the same detector; the corners are compared with the projected truth. The
// renderer turns out exact, and the outward bias (tags too large, more so the smaller and more
// foreshortened they are) libapriltag's: it is there on the exact images too
// (docs/calibration.md, "Rendered images").

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <vector>

#include "camnet/detection/tag_detector.h"
#include "camnet/sim/renderer.h"
#include "camnet/target/target_config.h"
#include "camnet/world/world_camera.h"
#include "test_support.h"

namespace camnet {
namespace {

constexpr double kPiBias = 3.14159265358979323846;
constexpr double kTagSize = 0.055;  // the paper target's black square

using Polygon = std::vector<Eigen::Vector2d>;

// Sutherland-Hodgman: the part of convex `poly` with sign * (p[axis] - bound) >= 0.
Polygon ClipHalfPlane(const Polygon& poly, int axis, double bound, double sign) {
  Polygon out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % n];
    const double da = sign * (a[axis] - bound);
    const double db = sign * (b[axis] - bound);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

double Area(const Polygon& poly) {
  double twice = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::abs(twice);
}

// Adds weight * (area of `poly` inside each pixel) to `coverage` (OpenCV pixels: pixel (c, r)
// covers [c - 0.5, c + 0.5] x [r - 0.5, r + 0.5]).
void Accumulate(const Polygon& poly, double weight, int width, int height,
                std::vector<double>& coverage) {
  double x_lo = HUGE_VAL, x_hi = -HUGE_VAL, y_lo = HUGE_VAL, y_hi = -HUGE_VAL;
  for (const Eigen::Vector2d& p : poly) {
    x_lo = std::min(x_lo, p.x());
    x_hi = std::max(x_hi, p.x());
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
  }
  const int c0 = std::max(0, static_cast<int>(std::floor(x_lo + 0.5)));
  const int c1 = std::min(width - 1, static_cast<int>(std::floor(x_hi + 0.5)));
  const int r0 = std::max(0, static_cast<int>(std::floor(y_lo + 0.5)));
  const int r1 = std::min(height - 1, static_cast<int>(std::floor(y_hi + 0.5)));
  for (int r = r0; r <= r1; ++r) {
    const Polygon row = ClipHalfPlane(ClipHalfPlane(poly, 1, r - 0.5, 1.0), 1, r + 0.5, -1.0);
    if (row.size() < 3) continue;
    for (int c = c0; c <= c1; ++c) {
      const Polygon cell = ClipHalfPlane(ClipHalfPlane(row, 0, c - 0.5, 1.0), 0, c + 0.5, -1.0);
      if (cell.size() >= 3)
        coverage[static_cast<std::size_t>(r) * width + c] += weight * Area(cell);
    }
  }
}

struct Scene {
  TargetModel target;  // drawn without occlusion: panels must not overlap in the image
  CameraModel camera;
  Eigen::Isometry3d T_cam_robot;  // robot frame = panel frame
};

TargetModel OneTagTarget() {
  TargetPanel panel;
  panel.index = 0;
  panel.name = "one";
  panel.width = 0.1;
  panel.height = 0.1;
  panel.tag_ids = {0};
  return TargetModel("tag36h11", {panel}, {MakeTargetTag(0, 0, Eigen::Vector2d::Zero(), kTagSize)});
}

// The panel `distance` m in front of the camera, tilted by `tilt` about the camera's x axis and
// turned by `spin` in its own plane, its centre offset by (dx, dy) m.
Scene MakeScene(double distance, double tilt, double spin, double dx, double dy,
                const TargetModel& target = OneTagTarget()) {
  Scene scene{target, CameraModel{}, Eigen::Isometry3d::Identity()};
  scene.camera.width = 640;
  scene.camera.height = 480;
  scene.camera.params << 790.0, 787.0, 322.4, 238.1, 0.0, 0.0, 0.0, 0.0, 0.0;
  const Eigen::Matrix3d facing = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  scene.T_cam_robot.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).matrix() * facing *
                               Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).matrix();
  scene.T_cam_robot.translation() = Eigen::Vector3d(dx, dy, distance);
  scene.T_cam_robot = scene.T_cam_robot * target.panels()[0].T_robot_panel.inverse();
  return scene;
}

RenderOptions CleanOptions(int supersample) {
  RenderOptions options;
  options.supersample = supersample;
  options.blur_sigma_px = 0.0;
  options.noise_sigma = 0.0;
  options.exposure_min = options.exposure_max = 1.0;
  options.background_texture = 0.0;
  options.draw_plate_edges = false;
  options.panel_shading = 0.0;
  return options;
}

Eigen::Vector2d ProjectPanelPoint(const Scene& scene, double x, double y, int panel = 0) {
  const Eigen::Isometry3d T_cam_panel =
      scene.T_cam_robot * scene.target.panels()[panel].T_robot_panel;
  return (scene.camera.K() * (T_cam_panel * Eigen::Vector3d(x, y, 0.0))).hnormalized();
}

// The exact box-filtered image of `scene` with `options`' grey levels.
GrayImage ReferenceRender(const Scene& scene, const RenderOptions& options) {
  const int w = scene.camera.width, h = scene.camera.height;
  std::vector<double> value(static_cast<std::size_t>(w) * h, options.background_level);
  apriltag_family_t* family = tag36h11_create();
  for (const TargetPanel& panel : scene.target.panels()) {
    const auto quad = [&](double x0, double y0, double x1, double y1) {
      return Polygon{ProjectPanelPoint(scene, x0, y0, panel.index),
                     ProjectPanelPoint(scene, x1, y0, panel.index),
                     ProjectPanelPoint(scene, x1, y1, panel.index),
                     ProjectPanelPoint(scene, x0, y1, panel.index)};
    };
    Accumulate(quad(-panel.width / 2, -panel.height / 2, panel.width / 2, panel.height / 2),
               options.white_level - options.background_level, w, h, value);
    for (const int id : panel.tag_ids) {
      const TargetTag& tag = *scene.target.FindTag(id);
      image_u8_t* bitmap = apriltag_to_image(family, id);
      const int n = bitmap->width;                               // 10 modules
      const double module = tag.size / family->width_at_border;  // 8 across the black square
      const double left = tag.center_panel.x() - 0.5 * n * module;
      const double top = tag.center_panel.y() + 0.5 * n * module;  // row 0 = panel +y
      for (int r = 0; r < n; ++r) {
        for (int c = 0; c < n; ++c) {
          if (bitmap->buf[r * bitmap->stride + c] != 0) continue;  // white: the paper already is
          Accumulate(quad(left + c * module, top - (r + 1) * module, left + (c + 1) * module,
                          top - r * module),
                     options.black_level - options.white_level, w, h, value);
        }
      }
      image_u8_destroy(bitmap);
    }
  }
  tag36h11_destroy(family);
  GrayImage image{w, h, std::vector<std::uint8_t>(value.size())};
  for (std::size_t i = 0; i < value.size(); ++i) {
    image.pixels[i] = static_cast<std::uint8_t>(std::clamp(std::lround(value[i]), 0L, 255L));
  }
  return image;
}

struct CornerStats {
  int tags = 0, corners = 0;
  double sum_sq = 0.0, sum_outward = 0.0;
  double Rms() const { return std::sqrt(sum_sq / std::max(1, corners)); }
  double Outward() const { return sum_outward / std::max(1, corners); }
};

void AddDetection(const Scene& scene, const GrayImage& image, TagDetector& detector,
                  CornerStats& stats) {
  const DetectionResult result = detector.Detect(ViewOf(image), 0, 0, &scene.target);
  for (const TagObservation& tag : result.observation.tags) {
    ++stats.tags;
    const TargetTag& model = *scene.target.FindTag(tag.tag_id);
    const auto corners_robot = scene.target.CornersInRobot(tag.tag_id);
    const Eigen::Vector2d centre =
        ProjectPanelPoint(scene, model.center_panel.x(), model.center_panel.y(), model.panel);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d truth =
          (scene.camera.K() * (scene.T_cam_robot * corners_robot[k])).hnormalized();
      const Eigen::Vector2d error = tag.corners[k] - truth;
      stats.sum_sq += error.squaredNorm();
      stats.sum_outward += error.dot((truth - centre).normalized());
      ++stats.corners;
    }
  }
}

// Sum over the image of (reference - rendered) / (white - black): how much more black area
// (px^2) the renderer draws than the ideal camera sees.
double ExtraBlackArea(const GrayImage& rendered, const GrayImage& reference,
                      const RenderOptions& options) {
  double sum = 0.0;
  for (std::size_t i = 0; i < rendered.pixels.size(); ++i) {
    sum += static_cast<double>(reference.pixels[i]) - rendered.pixels[i];
  }
  return sum / (options.white_level - options.black_level);
}

// The paper target's panel k (3 x 3 tags), alone.
TargetModel PaperPanel(int k) {
  const TargetModel paper = LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  TargetPanel panel = paper.panels()[k];
  panel.index = 0;
  std::vector<TargetTag> tags;
  for (TargetTag tag : paper.tags()) {
    if (tag.panel != k) continue;
    tag.panel = 0;
    tags.push_back(tag);
  }
  return TargetModel(paper.family(), {panel}, tags);
}

double Perimeter(const Scene& scene) {
  double total = 0.0;
  for (const TargetTag& tag : scene.target.tags()) {
    std::array<Eigen::Vector2d, 4> uv;
    const auto corners_robot = scene.target.CornersInRobot(tag.id);
    for (int k = 0; k < 4; ++k) {
      uv[k] = (scene.camera.K() * (scene.T_cam_robot * corners_robot[k])).hnormalized();
    }
    for (int k = 0; k < 4; ++k) total += (uv[(k + 1) % 4] - uv[k]).norm();
  }
  return total;
}

DetectorOptions FullResolution(bool subpixel_edges) {
  DetectorOptions options;
  options.quad_decimate = 1.0;  // config/detector.yaml
  options.subpixel_edges = subpixel_edges;
  return options;
}

// The renderer draws what an ideal area-sampling camera sees: the difference of its grey levels
// from the exact image, as black area per pixel of tag outline (every module edge and the
// paper's edge count in it), stays within 0.015 px either way and averages to nothing, and
// the detector's corners on its images match those on the exact images, tilt by tilt.
TEST(RenderCornerBias, RendererMatchesTheExactBoxFilter) {
  TagDetector libapriltag(FullResolution(false));
  double sum_shift = 0.0;
  int num_configs = 0;
  for (const TargetModel& target : {OneTagTarget(), PaperPanel(0)}) {
    const RenderOptions options = CleanOptions(3);
    const Renderer renderer(target, options);
    for (const double distance : {1.0, 1.5, 2.2}) {
      for (const double tilt_deg : {0.0, 30.0, 50.0}) {
        CornerStats exact, rendered;
        double extra_black = 0.0, perimeter = 0.0;
        for (int i = 0; i < 6; ++i) {
          const Scene scene = MakeScene(distance, tilt_deg * kPiBias / 180.0, 0.13 * i,
                                        0.0137 * (i % 3) - 0.02, 0.011 * (i / 3) - 0.01, target);
          const GrayImage reference = ReferenceRender(scene, options);
          const GrayImage image = renderer.Render(scene.camera, scene.T_cam_robot, 1);
          AddDetection(scene, reference, libapriltag, exact);
          AddDetection(scene, image, libapriltag, rendered);
          extra_black += ExtraBlackArea(image, reference, options);
          perimeter += Perimeter(scene);
        }
        std::printf(
            "[ render ] %zu tags, %.1f m, %2.0f deg: extra black %+.4f px per px of outline; "
            "libapriltag corners: exact RMS %.3f outward %+.3f, rendered RMS %.3f outward "
            "%+.3f px\n",
            target.NumTags(), distance, tilt_deg, extra_black / perimeter, exact.Rms(),
            exact.Outward(), rendered.Rms(), rendered.Outward());
        EXPECT_LT(std::abs(extra_black / perimeter), 0.015);
        sum_shift += extra_black / perimeter;
        ++num_configs;
        EXPECT_EQ(rendered.tags, exact.tags);
        EXPECT_NEAR(rendered.Rms(), exact.Rms(), 0.01);
        EXPECT_NEAR(rendered.Outward(), exact.Outward(), 0.01);
      }
    }
  }
  EXPECT_LT(std::abs(sum_shift / num_configs), 0.002);
}

// The near test camera's view of the robot turning in place, each panel drawn alone by the
// exact box filter: libapriltag's corners carry the outward bias on these exact images (its
// refine_edges on borders under ~2.5 px), TagDetector's re-measured edges do not.
TEST(RenderCornerBias, OutwardBiasIsLibapriltagsAndSubpixelEdgesRemoveIt) {
  TagDetector libapriltag(FullResolution(false));
  TagDetector camnet(FullResolution(true));
  const TargetModel paper = LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 790.0, 786.0, 326.0, 234.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  const Eigen::Isometry3d T_world_cam = LookAtPose({-1.0, 0.0, 1.7}, {0.0, 0.0, 0.49});
  const RenderOptions options = CleanOptions(3);
  std::vector<TargetModel> panels;
  for (int k = 0; k < 6; ++k) panels.push_back(PaperPanel(k));
  CornerStats before, after;
  for (int i = 0; i < 30; ++i) {
    Eigen::Isometry3d T_world_robot = Eigen::Isometry3d::Identity();
    T_world_robot.linear() = Eigen::AngleAxisd(0.21 * i, Eigen::Vector3d::UnitZ()).matrix();
    const Eigen::Isometry3d T_cam_robot = T_world_cam.inverse() * T_world_robot;
    for (int k = 0; k < 6; ++k) {
      const Scene one{panels[k], camera, T_cam_robot * paper.panels()[k].T_robot_panel};
      const GrayImage exact = ReferenceRender(one, options);
      AddDetection(one, exact, libapriltag, before);
      AddDetection(one, exact, camnet, after);
    }
  }
  std::printf(
      "[ exact ] near camera, panels alone: libapriltag %d tags RMS %.3f outward %+.3f px | "
      "subpixel edges %d tags RMS %.3f outward %+.3f px\n",
      before.tags, before.Rms(), before.Outward(), after.tags, after.Rms(), after.Outward());
  EXPECT_GE(before.tags, 300);
  EXPECT_EQ(after.tags, before.tags);
  EXPECT_GT(before.Outward(), 0.03);
  EXPECT_LT(std::abs(after.Outward()), 0.02);
  EXPECT_LT(after.Rms(), 0.6 * before.Rms());
}

}  // namespace
}  // namespace camnet
