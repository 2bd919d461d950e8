#include "camnet/geometry/pose2.h"

#include <cmath>
#include <numbers>

namespace camnet {

double WrapAngle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // std::remainder is exact and lands in [-pi, pi]; fold -pi onto +pi.
  double wrapped = std::remainder(angle, kTwoPi);
  if (wrapped <= -std::numbers::pi) wrapped += kTwoPi;
  return wrapped;
}

Vec3 ToVector(const Pose2& p) { return Vec3(p.x, p.y, p.theta); }

Pose2 Pose2FromVector(const Vec3& v) { return Pose2{v.x(), v.y(), WrapAngle(v.z())}; }

Pose2 Compose(const Pose2& a_b, const Pose2& b_c) {
  const double c = std::cos(a_b.theta);
  const double s = std::sin(a_b.theta);
  return Pose2{a_b.x + c * b_c.x - s * b_c.y, a_b.y + s * b_c.x + c * b_c.y,
               WrapAngle(a_b.theta + b_c.theta)};
}

Pose2 Inverse(const Pose2& a_b) {
  const double c = std::cos(a_b.theta);
  const double s = std::sin(a_b.theta);
  return Pose2{-(c * a_b.x + s * a_b.y), s * a_b.x - c * a_b.y, WrapAngle(-a_b.theta)};
}

Pose2 Between(const Pose2& w_a, const Pose2& w_b) {
  const double c = std::cos(w_a.theta);
  const double s = std::sin(w_a.theta);
  const double dx = w_b.x - w_a.x;
  const double dy = w_b.y - w_a.y;
  return Pose2{c * dx + s * dy, -s * dx + c * dy, WrapAngle(w_b.theta - w_a.theta)};
}

Pose3 Lift(const Pose2& p) {
  Pose3 T = Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(p.theta, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(p.x, p.y, 0.0);
  return T;
}

Pose2 ProjectToPose2(const Pose3& T) {
  const Mat3 R = T.rotation();
  return Pose2{T.translation().x(), T.translation().y(), std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Matrix3d ComposeJacobianLeft(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  Eigen::Matrix3d J;
  J << 1.0, 0.0, -s * b.x - c * b.y,  //
      0.0, 1.0, c * b.x - s * b.y,    //
      0.0, 0.0, 1.0;
  return J;
}

Eigen::Matrix3d ComposeJacobianRight(const Pose2& a, const Pose2& /*b*/) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  Eigen::Matrix3d J;
  J << c, -s, 0.0,  //
      s, c, 0.0,    //
      0.0, 0.0, 1.0;
  return J;
}

Eigen::Matrix3d InverseJacobian(const Pose2& a) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  const Pose2 inv = Inverse(a);
  Eigen::Matrix3d J;
  J << -c, -s, inv.y,  //
      s, -c, -inv.x,   //
      0.0, 0.0, -1.0;
  return J;
}

Eigen::Matrix3d BetweenJacobianFirst(const Pose2& w_a, const Pose2& w_b) {
  const double c = std::cos(w_a.theta);
  const double s = std::sin(w_a.theta);
  const Pose2 a_b = Between(w_a, w_b);
  Eigen::Matrix3d J;
  J << -c, -s, a_b.y,  //
      s, -c, -a_b.x,   //
      0.0, 0.0, -1.0;
  return J;
}

Eigen::Matrix3d BetweenJacobianSecond(const Pose2& w_a, const Pose2& /*w_b*/) {
  const double c = std::cos(w_a.theta);
  const double s = std::sin(w_a.theta);
  Eigen::Matrix3d J;
  J << c, s, 0.0,  //
      -s, c, 0.0,  //
      0.0, 0.0, 1.0;
  return J;
}

Eigen::Matrix<double, 6, 3> LiftJacobian(const Pose2& /*p*/) {
  // dt = (dx, dy, 0); Rz(theta + d) = Exp(d e_z) Rz(theta), so dphi = (0, 0, d).
  Eigen::Matrix<double, 6, 3> J = Eigen::Matrix<double, 6, 3>::Zero();
  J(0, 0) = 1.0;
  J(1, 1) = 1.0;
  J(5, 2) = 1.0;
  return J;
}

}  // namespace camnet
