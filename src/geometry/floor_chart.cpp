#include "camnet/geometry/floor_chart.h"

#include <cmath>

#include "camnet/geometry/so3.h"

namespace camnet {
namespace {

Mat3 RotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// SE(2)'s V(a): Exp(rho, a) translates by V(a) rho.
Mat2 PlanarV(double a) {
  double s_over_a = 0.0;
  double one_minus_c_over_a = 0.0;
  if (std::abs(a) < 1e-4) {  // series; the next terms are below 1e-18
    const double a2 = a * a;
    s_over_a = 1.0 - a2 / 6.0;
    one_minus_c_over_a = a / 2.0 - a * a2 / 24.0;
  } else {
    s_over_a = std::sin(a) / a;
    one_minus_c_over_a = (1.0 - std::cos(a)) / a;
  }
  Mat2 V;
  V << s_over_a, -one_minus_c_over_a, one_minus_c_over_a, s_over_a;
  return V;
}

}  // namespace

Pose3 FloorChartPlus(const Pose3& T0, const Vec6& zeta) {
  const double a = zeta(5);
  const Mat3 Rz = RotZ(a);
  Pose3 out = Pose3::Identity();
  out.linear() = Rz * ExpSO3(Vec3(zeta(3), zeta(4), 0.0)) * T0.linear();
  Vec3 t = T0.translation();
  t.z() += zeta(2);
  out.translation() = Rz * t;
  out.translation().head<2>() += PlanarV(a) * zeta.head<2>();
  return out;
}

Vec6 FloorChartMinus(const Pose3& T1, const Pose3& T0) {
  // M = Rz(a) Exp(b) with b horizontal. Exp(b) is the shortest turn taking e_z to u = Exp(b) e_z,
  // and conjugating by Rz(a) gives M = Q Rz(a) with Q the shortest turn taking e_z to M e_z.
  const Mat3 M = T1.linear() * T0.linear().transpose();
  const Mat3 Q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), M * Vec3::UnitZ())
                     .normalized()
                     .toRotationMatrix();
  const Mat3 Rz = Q.transpose() * M;
  const double a = std::atan2(Rz(1, 0), Rz(0, 0));
  const Vec3 b = RotZ(-a) * LogSO3(Q);
  Vec6 zeta;
  zeta(2) = T1.translation().z() - T0.translation().z();
  zeta(3) = b.x();
  zeta(4) = b.y();
  zeta(5) = a;
  const Vec2 moved =
      T1.translation().head<2>() - RotZ(a).topLeftCorner<2, 2>() * T0.translation().head<2>();
  zeta.head<2>() = PlanarV(a).inverse() * moved;
  return zeta;
}

Mat6 FloorChartFromBoxPlus(const Pose3& T0) {
  // First order: the turn a about the origin moves t0 by a e_z x t0 = a (-t0_y, t0_x, 0), which
  // the box-plus translation includes and rho does not.
  Mat6 A = Mat6::Identity();
  A(0, 5) = T0.translation().y();
  A(1, 5) = -T0.translation().x();
  return A;
}

}  // namespace camnet
