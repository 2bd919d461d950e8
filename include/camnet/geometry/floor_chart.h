#pragma once
// The floor chart: a second set of local coordinates on SE(3) for reading pose uncertainty in a
// world whose z axis is vertical and whose robot drives on the floor (docs/conventions.md).
//
// A robot's heading error turns everything it maps afterwards about a vertical axis through
// some pivot. The box-plus tangent (pose3.h) adds translations, so that turn is a curve in it (a
// "banana": the position swings on an arc), and a Gaussian there is a straight ellipse tangent
// to the arc. In the floor chart the same turn is a straight line through 0, because the planar
// part is SE(2)'s exponential map (Long et al., RSS 2012: the banana is Gaussian in exponential
// coordinates). Height and tilt are measured against the floor, not accumulated along the path,
// so they stay additive (a full SE(3) exponential would mix tilt into height through the lever
// arm from the origin).
//
// Coordinates zeta = (rho_x, rho_y, dz, b_x, b_y, a) about a pose T0 = (R0, t0):
//   FloorChartPlus(T0, zeta) = G(rho, a) * (Exp(b) R0, t0 + dz e_z),  b = (b_x, b_y, 0),
// with G(rho, a) the planar rigid motion of SE(2)'s Exp(rho, a) lifted to 3-D (a turn Rz(a)
// about the vertical axis through the world origin, then the translation (V(a) rho, 0)).
// A turn by a about the vertical axis through (p_x, p_y) has zeta = (a p_y, -a p_x, 0, 0, 0, a)
// exactly, at any angle. To first order zeta = A(T0) BoxMinus(T1, T0) (FloorChartFromBoxPlus),
// so a 6x6 covariance P in the box-plus tangent at T0 is A P A^T in the floor chart at T0.

#include "camnet/geometry/types.h"

namespace camnet {

// The pose at zeta from T0.
Pose3 FloorChartPlus(const Pose3& T0, const Vec6& zeta);
// zeta with FloorChartPlus(T0, zeta) = T1. Defined for every rotation whose z axis is not
// turned upside down relative to T0's (a tilt difference below 180 degrees); exact inverse of
// FloorChartPlus for |a| < pi.
Vec6 FloorChartMinus(const Pose3& T1, const Pose3& T0);
// A = d FloorChartMinus(T0 [+] xi, T0) / d xi at xi = 0: the identity but for
// A(0, 5) = t0_y and A(1, 5) = -t0_x.
Mat6 FloorChartFromBoxPlus(const Pose3& T0);

}  // namespace camnet
