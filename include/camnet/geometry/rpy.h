#pragma once
// Roll-pitch-yaw, only for the EKF's 6-parameter camera state (the paper's
// parameterization). Z-Y-X convention:
//   R = Rz(yaw) * Ry(pitch) * Rx(roll),  rpy = (roll, pitch, yaw).
// Never difference these angles directly: pitch reaches +-90 deg when a camera
// looks straight down or the target faces a camera head-on.

#include "camnet/geometry/types.h"

namespace camnet {

// Below this |cos(pitch)|, RpyFromRotation treats the rotation as gimbal-locked.
inline constexpr double kRpyGimbalLockCos = 1e-10;
// Below this |cos(pitch)|, LeftTangentToRpyRate refuses (E is singular at +-90 deg).
inline constexpr double kRpySingularCos = 1e-9;

Mat3 RotationFromRpy(const Vec3& rpy);

// The (roll, pitch, yaw) of R with pitch in [-pi/2, pi/2], roll and yaw in
// (-pi, pi]. Pitch is accurate to ~1e-15 rad everywhere, including next to
// +-90 deg. When |cos(pitch)| < kRpyGimbalLockCos only roll+-yaw is defined:
// roll = 0 and yaw carries the combined angle.
Vec3 RpyFromRotation(const Mat3& R);

// E(rpy) with Exp(E d) * R(rpy) ~= R(rpy + d): the world-frame (left) rotation
// caused by a change of the angles. Columns: Rz Ry e_x, Rz e_y, e_z.
Mat3 RpyRateToLeftTangent(const Vec3& rpy);
// E(rpy)^-1: the angle change that produces a left rotation perturbation.
// Throws std::domain_error when |cos(pitch)| < kRpySingularCos.
Mat3 LeftTangentToRpyRate(const Vec3& rpy);

}  // namespace camnet
