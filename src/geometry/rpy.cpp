#include "camnet/geometry/rpy.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace camnet {

Mat3 RotationFromRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 RpyFromRotation(const Mat3& R) {
  // R = Rz(y) Ry(p) Rx(r) has first column (cy cp, sy cp, -sp), so
  // cos(pitch) = |(R00, R10)| >= 0 and pitch = atan2(-R20, cos(pitch)): no asin,
  // and full accuracy next to +-90 deg where cos(pitch) is tiny but exact.
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  double yaw;
  double roll;
  if (cos_pitch < kRpyGimbalLockCos) {
    // Gimbal lock: R = Rz(yaw -+ roll) Ry(+-90 deg), and (-R01, R11) is
    // (sin, cos) of that combined angle for either sign of pitch.
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  } else {
    yaw = std::atan2(R(1, 0), R(0, 0));
    // Roll from M = Rz(yaw)^T R = Ry(p) Rx(r), whose (1,1), (1,2) entries are
    // (cos r, -sin r): full-scale entries, so roll stays consistent with the
    // yaw just chosen even when yaw itself is poorly conditioned (cos pitch small).
    const double cy = std::cos(yaw);
    const double sy = std::sin(yaw);
    const double m11 = -sy * R(0, 1) + cy * R(1, 1);
    const double m12 = -sy * R(0, 2) + cy * R(1, 2);
    roll = std::atan2(-m12, m11);
  }
  return Vec3(roll, pitch, yaw);
}

Mat3 RpyRateToLeftTangent(const Vec3& rpy) {
  const double cp = std::cos(rpy.y());
  const double sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z());
  const double sy = std::sin(rpy.z());
  Mat3 E;
  E << cy * cp, -sy, 0.0,  //
      sy * cp, cy, 0.0,    //
      -sp, 0.0, 1.0;
  return E;
}

Mat3 LeftTangentToRpyRate(const Vec3& rpy) {
  const double cp = std::cos(rpy.y());
  if (std::abs(cp) < kRpySingularCos) {
    throw std::domain_error("LeftTangentToRpyRate: pitch " + std::to_string(rpy.y()) +
                            " rad is at +-90 deg, where roll-pitch-yaw rates are undefined");
  }
  const double sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z());
  const double sy = std::sin(rpy.z());
  // Closed-form inverse of RpyRateToLeftTangent (its determinant is cos(pitch)).
  Mat3 E_inv;
  E_inv << cy / cp, sy / cp, 0.0,  //
      -sy, cy, 0.0,                //
      cy * sp / cp, sy * sp / cp, 1.0;
  return E_inv;
}

}  // namespace camnet
