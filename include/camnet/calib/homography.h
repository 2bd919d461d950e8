#pragma once
// Plane-to-image homographies, the first step of Zhang's calibration: for points (x, y) on the
// plane z = 0 of a frame `plane`, a pinhole camera without distortion maps them to pixels by
//   s [u v 1]^T = K [r1 r2 t] [x y 1]^T = H [x y 1]^T,
// with T_cam_plane = [r1 r2 r3 | t].

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace camnet {

// The homography H (pixels <- plane), scaled so that H(2,2) = 1 when that is possible (unit
// Frobenius norm otherwise), from at least 4 correspondences: a normalized DLT refined by
// Levenberg-Marquardt on the reprojection error (cv::findHomography, method 0, all points).
// Throws std::invalid_argument for fewer than 4 points or mismatched sizes, std::runtime_error
// when the points are degenerate (e.g. collinear) and no homography exists.
Eigen::Matrix3d EstimateHomography(const std::vector<Eigen::Vector2d>& points_plane,
                                   const std::vector<Eigen::Vector2d>& pixels);

// The plane's pose in the camera from its homography and the camera matrix (Zhang 2000, §3.1):
// lambda = 1 / |K^-1 h1|, r1 = lambda K^-1 h1, r2 = lambda K^-1 h2, t = lambda K^-1 h3, with the
// sign chosen so the plane is in front of the camera (t_z > 0) and [r1 r2 r1xr2] projected onto
// the nearest rotation (SVD), since noise makes the columns not exactly orthonormal.
Eigen::Isometry3d PoseFromHomography(const Eigen::Matrix3d& K, const Eigen::Matrix3d& H);

}  // namespace camnet
