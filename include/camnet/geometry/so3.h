#pragma once
// SO(3) essentials on rotation vectors (axis * angle, radians). Exp/Log are
// accurate from 1e-12 rad up to and including pi; Log returns an angle in
// [0, pi] (at exactly pi either sign of the axis is a valid answer).
//
// Jacobians follow the usual definitions (Barfoot, "State Estimation for
// Robotics", 7.1.5): for small d,
//   Exp(w + d) ~= Exp(LeftJacobianSO3(w) d) Exp(w) = Exp(w) Exp(RightJacobianSO3(w) d).

#include "camnet/geometry/types.h"

namespace camnet {

// The skew-symmetric matrix with Hat(a) * b = a x b.
Mat3 Hat(const Vec3& v);
// Inverse of Hat; reads the (antisymmetric part of the) matrix.
Vec3 Vee(const Mat3& m);

// Rotation matrix of the rotation vector w.
Mat3 ExpSO3(const Vec3& w);
// Rotation vector of a rotation matrix (re-orthonormalized through a unit quaternion).
Vec3 LogSO3(const Mat3& R);

// J_l(w): Exp(w + d) ~= Exp(J_l(w) d) Exp(w).
Mat3 LeftJacobianSO3(const Vec3& w);
// J_l(w)^-1, finite for |w| < 2 pi.
Mat3 LeftJacobianInvSO3(const Vec3& w);
// J_r(w) = J_l(-w) = J_l(w)^T: Exp(w + d) ~= Exp(w) Exp(J_r(w) d).
Mat3 RightJacobianSO3(const Vec3& w);
// J_r(w)^-1.
Mat3 RightJacobianInvSO3(const Vec3& w);

}  // namespace camnet
