#include "target/panel_geometry.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

namespace camnet::internal {
namespace {

constexpr double kParallelSine = 1e-9;

std::string Millimetres(double metres) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << metres * 1e3 << " mm";
  return out.str();
}

// Parameter interval [lo, hi] of the 2-D line q + s e inside the rectangle
// |x| <= half.x, |y| <= half.y (grown by the tolerance so a line along an edge
// counts as inside); lo > hi when they miss.
std::pair<double, double> ClipLineToRectangle(const Eigen::Vector2d& q, const Eigen::Vector2d& e,
                                              const Eigen::Vector2d& half) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 2; ++i) {
    const double limit = half[i] + kGeometryTolerance;
    if (std::abs(e[i]) < 1e-12) {
      if (std::abs(q[i]) > limit) return {1.0, 0.0};
      continue;
    }
    double s0 = (-limit - q[i]) / e[i];
    double s1 = (limit - q[i]) / e[i];
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
  }
  return {lo, hi};
}

// How far a panel-frame point lies inside the rectangle (negative: outside).
double DepthInside(const Eigen::Vector2d& p, const Eigen::Vector2d& half) {
  return std::min(half.x() - std::abs(p.x()), half.y() - std::abs(p.y()));
}

// Area of the convex polygon `poly` clipped to the rectangle (Sutherland-Hodgman).
double ClippedArea(std::vector<Eigen::Vector2d> poly, const Eigen::Vector2d& half) {
  // Each half-plane as (axis, sign): sign * p[axis] <= half[axis].
  const std::array<std::pair<int, double>, 4> planes = {{{0, 1.0}, {0, -1.0}, {1, 1.0}, {1, -1.0}}};
  for (const auto& [axis, sign] : planes) {
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& a = poly[i];
      const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
      const double da = half[axis] - sign * a[axis];
      const double db = half[axis] - sign * b[axis];
      if (da >= 0) out.push_back(a);
      if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    poly = std::move(out);
    if (poly.empty()) return 0.0;
  }
  double twice_area = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    twice_area += a.x() * b.y() - a.y() * b.x();
  }
  return std::abs(twice_area) / 2.0;
}

}  // namespace

Eigen::Matrix3d VerticalPanelRotation(double facing_yaw) {
  const Eigen::Vector3d z_axis(std::cos(facing_yaw), std::sin(facing_yaw), 0.0);
  const Eigen::Vector3d y_axis = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d R;
  R.col(0) = y_axis.cross(z_axis);
  R.col(1) = y_axis;
  R.col(2) = z_axis;
  return R;
}

Eigen::Matrix3d RotationFromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool SquareInsideRectangle(const Eigen::Vector2d& center, double side, double width,
                           double height) {
  return std::abs(center.x()) + side / 2 <= width / 2 + kGeometryTolerance &&
         std::abs(center.y()) + side / 2 <= height / 2 + kGeometryTolerance;
}

bool SquaresOverlap(const Eigen::Vector2d& center_a, double side_a, const Eigen::Vector2d& center_b,
                    double side_b) {
  const double reach = (side_a + side_b) / 2 - kGeometryTolerance;
  return std::abs(center_a.x() - center_b.x()) < reach &&
         std::abs(center_a.y() - center_b.y()) < reach;
}

std::optional<std::string> PanelIntersection(const TargetPanel& a, const TargetPanel& b) {
  const Eigen::Matrix3d& Ra = a.T_robot_panel.linear();
  const Eigen::Matrix3d& Rb = b.T_robot_panel.linear();
  const Eigen::Vector3d ta = a.T_robot_panel.translation();
  const Eigen::Vector3d tb = b.T_robot_panel.translation();
  const Eigen::Vector3d na = Ra.col(2);
  const Eigen::Vector3d nb = Rb.col(2);
  const Eigen::Vector2d half_a(a.width / 2, a.height / 2);
  const Eigen::Vector2d half_b(b.width / 2, b.height / 2);

  const Eigen::Vector3d direction = na.cross(nb);
  if (direction.norm() < kParallelSine) {
    if (std::abs(na.dot(tb - ta)) > kGeometryTolerance) return std::nullopt;
    // Coplanar: the area b's rectangle covers inside a's.
    std::vector<Eigen::Vector2d> corners_b;
    for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const Eigen::Vector3d p_robot =
          b.T_robot_panel * Eigen::Vector3d(sx * half_b.x(), sy * half_b.y(), 0.0);
      corners_b.push_back((a.T_robot_panel.inverse() * p_robot).head<2>());
    }
    const double area = ClippedArea(corners_b, half_a);
    if (area <= kGeometryTolerance * kGeometryTolerance * 100) return std::nullopt;
    std::ostringstream out;
    out << "coplanar and overlapping (" << std::fixed << std::setprecision(1) << area * 1e4
        << " cm^2 in common)";
    return out.str();
  }

  // The line where the two planes meet, clipped by each rectangle.
  const Eigen::Vector3d d = direction.normalized();
  Eigen::Matrix3d A;
  A.row(0) = na.transpose();
  A.row(1) = nb.transpose();
  A.row(2) = d.transpose();
  const Eigen::Vector3d p0 =
      A.colPivHouseholderQr().solve(Eigen::Vector3d(na.dot(ta), nb.dot(tb), 0.0));
  const auto to_a = [&](const Eigen::Vector3d& p) -> Eigen::Vector2d {
    return (Ra.transpose() * (p - ta)).head<2>();
  };
  const auto to_b = [&](const Eigen::Vector3d& p) -> Eigen::Vector2d {
    return (Rb.transpose() * (p - tb)).head<2>();
  };
  const auto [lo_a, hi_a] = ClipLineToRectangle(to_a(p0), (Ra.transpose() * d).head<2>(), half_a);
  const auto [lo_b, hi_b] = ClipLineToRectangle(to_b(p0), (Rb.transpose() * d).head<2>(), half_b);
  const double lo = std::max(lo_a, lo_b);
  const double hi = std::min(hi_a, hi_b);
  if (hi - lo <= kGeometryTolerance) return std::nullopt;
  // The common segment's midpoint is interior to a rectangle unless the
  // segment runs along that rectangle's edge.
  const Eigen::Vector3d mid = p0 + d * ((lo + hi) / 2);
  const double depth_a = DepthInside(to_a(mid), half_a);
  const double depth_b = DepthInside(to_b(mid), half_b);
  if (depth_a <= kGeometryTolerance && depth_b <= kGeometryTolerance) return std::nullopt;
  return "intersecting along a " + Millimetres(hi - lo) + " segment through " +
         (depth_a > kGeometryTolerance && depth_b > kGeometryTolerance
              ? std::string("both faces")
              : "the face of '" + (depth_a > kGeometryTolerance ? a.name : b.name) + "'");
}

std::optional<std::string> NonRigidReason(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return "the pose has non-finite entries";
  if (!T.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-12))
    return "the pose's last row is not 0 0 0 1";
  const Eigen::Matrix3d R = T.linear();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-9))
    return "the pose's rotation is not orthonormal";
  if (R.determinant() < 0) return "the pose's rotation is a reflection (det = -1)";
  return std::nullopt;
}

}  // namespace camnet::internal
