#include "camnet/geometry/so3.h"

#include <cmath>

namespace camnet {
namespace {

// Below this angle the closed forms lose digits to cancellation; the Taylor
// series (to theta^4) are exact to double precision there.
constexpr double kSmallAngle = 1e-3;

}  // namespace

Mat3 Hat(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

Vec3 Vee(const Mat3& m) {
  return 0.5 * Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Mat3 ExpSO3(const Vec3& w) {
  // Through the unit quaternion (cos(theta/2), sin(theta/2)/theta * w): no
  // division by a small angle and no loss of orthonormality near pi.
  const double theta = w.norm();
  const double half = 0.5 * theta;
  const double theta2 = theta * theta;
  const double s =
      theta < kSmallAngle ? 0.5 - theta2 / 48.0 + theta2 * theta2 / 3840.0 : std::sin(half) / theta;
  const Eigen::Quaterniond q(std::cos(half), s * w.x(), s * w.y(), s * w.z());
  return q.toRotationMatrix();
}

Vec3 LogSO3(const Mat3& R) {
  // Eigen converts with Shepperd's method (largest-diagonal branch), which
  // stays accurate near pi where the trace formula acos((tr - 1) / 2) fails.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double sin_half = v.norm();
  const double cos_half = q.w();
  // theta = 2 atan2(sin_half, cos_half) in [0, pi]; w = theta / sin_half * v.
  double scale;
  if (sin_half < 0.5 * kSmallAngle) {
    // 2 atan(x) / x * (1 / cos_half) with x = sin_half / cos_half.
    const double x2 = sin_half * sin_half / (cos_half * cos_half);
    scale = 2.0 / cos_half * (1.0 - x2 / 3.0 + x2 * x2 / 5.0);
  } else {
    scale = 2.0 * std::atan2(sin_half, cos_half) / sin_half;
  }
  return scale * v;
}

Mat3 LeftJacobianSO3(const Vec3& w) {
  const double theta = w.norm();
  const double theta2 = theta * theta;
  double a;  // (1 - cos theta) / theta^2
  double b;  // (theta - sin theta) / theta^3
  if (theta < kSmallAngle) {
    a = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
    b = 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0;
  } else {
    const double sin_half = std::sin(0.5 * theta);
    a = 2.0 * sin_half * sin_half / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Mat3 W = Hat(w);
  return Mat3::Identity() + a * W + b * W * W;
}

Mat3 LeftJacobianInvSO3(const Vec3& w) {
  const double theta = w.norm();
  const double theta2 = theta * theta;
  double c;  // 1 / theta^2 - cot(theta / 2) / (2 theta), finite at theta = pi
  if (theta < kSmallAngle) {
    c = 1.0 / 12.0 + theta2 / 720.0 + theta2 * theta2 / 30240.0;
  } else {
    const double half = 0.5 * theta;
    c = 1.0 / theta2 - std::cos(half) / (2.0 * theta * std::sin(half));
  }
  const Mat3 W = Hat(w);
  return Mat3::Identity() - 0.5 * W + c * W * W;
}

Mat3 RightJacobianSO3(const Vec3& w) { return LeftJacobianSO3(-w); }

Mat3 RightJacobianInvSO3(const Vec3& w) { return LeftJacobianInvSO3(-w); }

}  // namespace camnet
