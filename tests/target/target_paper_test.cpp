// The paper's target (config/target_paper.yaml): its counts, ids and layout,
// and the plate angles recovered from the corner geometry alone.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

TargetModel PaperTargetModel() {
  return LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
}

std::vector<Eigen::Vector3d> PanelCornersInRobot(const TargetModel& target, int panel) {
  std::vector<Eigen::Vector3d> points;
  for (const int id : target.panels()[panel].tag_ids) {
    for (const Eigen::Vector3d& p : target.CornersInRobot(id)) points.push_back(p);
  }
  return points;
}

struct FittedPlane {
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;  // out of the printed face
  double max_residual;
};

// Least-squares plane through the corners; the normal is oriented by the tags'
// winding (p0 -> p1 -> p3 is counter-clockwise seen from the printed side).
FittedPlane FitPlane(const TargetModel& target, int panel) {
  const auto points = PanelCornersInRobot(target, panel);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= points.size();
  Eigen::MatrixXd centred(3, points.size());
  for (std::size_t i = 0; i < points.size(); ++i) centred.col(i) = points[i] - centroid;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullU);
  Eigen::Vector3d normal = svd.matrixU().col(2);
  const auto c = target.CornersInRobot(target.panels()[panel].tag_ids.front());
  if (normal.dot((c[1] - c[0]).cross(c[3] - c[0])) < 0) normal = -normal;
  double max_residual = 0;
  for (const auto& p : points)
    max_residual = std::max(max_residual, std::abs(normal.dot(p - centroid)));
  return {centroid, normal, max_residual};
}

TEST(PaperTargetModel, SixPanelsOf3x3Tags) {
  const TargetModel target = PaperTargetModel();
  EXPECT_EQ(target.family(), "tag36h11");
  ASSERT_EQ(target.panels().size(), 6u);
  EXPECT_EQ(target.NumTags(), 54u);
  EXPECT_EQ(target.NumCorners(), 216u);
  for (int k = 0; k < 6; ++k) {
    const TargetPanel& panel = target.panels()[k];
    EXPECT_EQ(panel.index, k);
    EXPECT_DOUBLE_EQ(panel.width, 0.2159);
    EXPECT_DOUBLE_EQ(panel.height, 0.2794);
    std::vector<int> ids = panel.tag_ids;
    std::sort(ids.begin(), ids.end());
    for (int i = 0; i < 9; ++i) EXPECT_EQ(ids[i], 9 * k + i) << "panel " << k;
    for (const int id : ids) {
      EXPECT_EQ(target.FindTag(id)->panel, k);
      EXPECT_DOUBLE_EQ(target.FindTag(id)->size, 0.055);
    }
  }
}

TEST(PaperTargetModel, TagsFormA3x3GridOnEachLetterPage) {
  // 5.5 cm squares 1.5 cm apart: centres 7 cm apart around the page centre,
  // ids in reading order (first row on top as printed).
  const TargetModel target = PaperTargetModel();
  for (int k = 0; k < 6; ++k) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const TargetTag* tag = target.FindTag(9 * k + 3 * r + c);
        ASSERT_NE(tag, nullptr);
        const double cx = 0.07 * (c - 1);
        const double cy = 0.07 * (1 - r);
        const std::array<Eigen::Vector3d, 4> expected = {
            Eigen::Vector3d(cx - 0.0275, cy - 0.0275, 0),
            Eigen::Vector3d(cx + 0.0275, cy - 0.0275, 0),
            Eigen::Vector3d(cx + 0.0275, cy + 0.0275, 0),
            Eigen::Vector3d(cx - 0.0275, cy + 0.0275, 0)};
        for (int i = 0; i < 4; ++i) {
          EXPECT_LT((tag->corners_panel[i] - expected[i]).norm(), 1e-12)
              << tag->id << " corner " << i;
        }
      }
    }
  }
}

TEST(PaperTargetModel, PanelsAreVerticalUprightAndAtRobotHeight) {
  const TargetModel target = PaperTargetModel();
  const auto [lo, hi] = target.ExtentInRobot();
  // Lowest tag corner: panel bottom 0.35 m + (0.2794 - 0.195) / 2 margin.
  EXPECT_NEAR(lo.z(), 0.35 + (0.2794 - 0.195) / 2, 1e-9);
  EXPECT_NEAR(hi.z(), 0.35 + (0.2794 + 0.195) / 2, 1e-9);
  for (int k = 0; k < 6; ++k) {
    const FittedPlane plane = FitPlane(target, k);
    EXPECT_LT(plane.max_residual, 1e-12) << "panel " << k;
    EXPECT_LT(std::abs(plane.normal.z()), 1e-12) << "panel " << k;
    // Seen from the front, every tag's p0 -> p3 runs straight up (printed upright).
    for (const int id : target.panels()[k].tag_ids) {
      const auto c = target.CornersInRobot(id);
      EXPECT_LT(((c[3] - c[0]).normalized() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    }
  }
}

TEST(PaperTargetModel, PlateAnglesRecoveredFromCornerGeometry) {
  const TargetModel target = PaperTargetModel();
  std::vector<FittedPlane> planes;
  for (int k = 0; k < 6; ++k) planes.push_back(FitPlane(target, k));

  // Pair back-to-back panels: opposite normals, faces one plate thickness apart
  // and overlapping when seen through the plate.
  std::vector<bool> used(6, false);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> plates;  // (point, direction) in xy
  for (int a = 0; a < 6; ++a) {
    if (used[a]) continue;
    for (int b = a + 1; b < 6; ++b) {
      if (used[b] || planes[a].normal.dot(planes[b].normal) > -1 + 1e-9) continue;
      const double separation = planes[a].normal.dot(planes[a].centroid - planes[b].centroid);
      if (std::abs(separation - 0.006) > 1e-9) continue;
      if ((planes[a].centroid - planes[b].centroid).norm() > 0.006 + 1e-9) continue;
      used[a] = used[b] = true;
      const Eigen::Vector2d mid = ((planes[a].centroid + planes[b].centroid) / 2).head<2>();
      const Eigen::Vector2d along(-planes[a].normal.y(), planes[a].normal.x());
      plates.push_back({mid, along});
    }
  }
  ASSERT_EQ(plates.size(), 3u);
  ASSERT_TRUE(std::all_of(used.begin(), used.end(), [](bool u) { return u; }));

  // The plates' mid-planes meet on one vertical axis: least-squares point.
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (const auto& [point, along] : plates) {
    const Eigen::Vector2d n(-along.y(), along.x());
    A += n * n.transpose();
    rhs += n * n.dot(point);
  }
  const Eigen::Vector2d axis = A.ldlt().solve(rhs);
  std::vector<double> azimuths;
  for (const auto& [point, along] : plates) {
    const Eigen::Vector2d n(-along.y(), along.x());
    EXPECT_LT(std::abs(n.dot(axis - point)), 1e-9) << "plates do not share one axis";
    const Eigen::Vector2d outward = point - axis;
    azimuths.push_back(std::atan2(outward.y(), outward.x()) * kRadToDeg);
  }
  std::sort(azimuths.begin(), azimuths.end());
  std::vector<double> angles = {azimuths[1] - azimuths[0], azimuths[2] - azimuths[1],
                                360.0 - (azimuths[2] - azimuths[0])};
  std::sort(angles.begin(), angles.end());
  EXPECT_NEAR(angles[0], 100.0, 1e-6);
  EXPECT_NEAR(angles[1], 120.0, 1e-6);
  EXPECT_NEAR(angles[2], 140.0, 1e-6);
}

TEST(PaperTargetModel, EachPanelFacesAwayFromTheAxis) {
  // A viewer in front of a face (1 m along its normal) sees the printed side:
  // the tags' winding is counter-clockwise on their screen, with p0 bottom-left.
  const TargetModel target = PaperTargetModel();
  for (int k = 0; k < 6; ++k) {
    const FittedPlane plane = FitPlane(target, k);
    const Eigen::Vector3d eye = plane.centroid + plane.normal;
    // Camera looking at the panel: z forward (-normal), y down, x = y cross z.
    const Eigen::Vector3d z = -plane.normal;
    const Eigen::Vector3d y = -Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d x = y.cross(z);
    for (const int id : target.panels()[k].tag_ids) {
      std::array<Eigen::Vector2d, 4> screen;
      const auto c = target.CornersInRobot(id);
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d p = c[i] - eye;
        screen[i] = Eigen::Vector2d(x.dot(p), y.dot(p)) / z.dot(p);
      }
      EXPECT_LT(screen[0].x(), screen[1].x());  // p0 left of p1
      EXPECT_GT(screen[0].y(), screen[3].y());  // p0 below p3 (image y down)
    }
  }
}

}  // namespace
}  // namespace camnet
