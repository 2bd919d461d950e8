#pragma once
// How poses are stored as Ceres parameter blocks, and the manifolds that move them.
//
//   SE(2) robot pose: [x, y, theta] (3). Tangent (dx, dy, dtheta) with theta re-wrapped: the
//     same (x, y, theta) parameters and covariance as the EKF's robot state.
//   SE(3) pose T_w_b: [tx, ty, tz, qx, qy, qz, qw] (7, one block). Tangent exactly camnet's
//     xi = (dt, dphi) of geometry/pose3.h: T [+] xi = (t + dt, Exp(dphi) R).
//
// Why a custom SE(3) manifold rather than ProductManifold<EuclideanManifold<3>,
// EigenQuaternionManifold>: Ceres' quaternion tangent is half the rotation vector, so every
// covariance, prior and trust-region step would need the factor-2 conversion of pose3.h. With
// this manifold, ceres::Covariance::GetCovarianceBlockInTangentSpace on a pose block returns
// the 6x6 covariance in (x, y, z, rx, ry, rz) directly, and translation and rotation live in
// one block so that call gives the whole pose covariance, cross terms included.

#include <array>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace ceres {
class Manifold;
}

namespace camnet {

inline constexpr int kPose2BlockSize = 3;
inline constexpr int kPose3BlockSize = 7;
inline constexpr int kPoseTangentSize = 6;

using Pose2Block = std::array<double, kPose2BlockSize>;
using Pose3Block = std::array<double, kPose3BlockSize>;

Pose2Block ToBlock(const Pose2& pose);
Pose2 Pose2FromBlock(const double* block);
Pose3Block ToBlock(const Pose3& pose);
// The quaternion is normalized (a solver leaves it unit only to rounding).
Pose3 Pose3FromBlock(const double* block);

// New manifolds for those blocks; the caller owns them (ceres::Problem takes ownership when
// given one in AddParameterBlock/SetManifold, unless told otherwise).
//   Pose2: Plus(x, d) = (x + dx, y + dy, Wrap(theta + dtheta)), Minus the wrapped difference.
//   Pose3: Plus = BoxPlus, Minus = BoxMinus of geometry/pose3.h.
ceres::Manifold* NewPose2Manifold();
ceres::Manifold* NewPose3Manifold();

}  // namespace camnet
