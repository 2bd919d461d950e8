#pragma once
// Zhang's closed-form intrinsics from plane homographies ("A flexible new technique for camera
// calibration", PAMI 2000, §3.1 and Appendix B), for a camera without skew.
//
// Each homography H = [h1 h2 h3] of a plane gives two linear constraints on the image of the
// absolute conic B = K^-T K^-1:  h1^T B h2 = 0 and h1^T B h1 - h2^T B h2 = 0. With zero skew
// B12 = 0, so b = (B11, B22, B13, B23, B33) has 5 entries, defined up to scale: the stacked
// system V b = 0 needs rank 4. It has it only when at least two planes are not parallel —
// parallel planes share their circular points and repeat the same two constraints. So the
// singular values of V say whether the intrinsics are determined at all: sigma4 / sigma1 is how
// strongly the weakest of the four needed constraints is present relative to the strongest;
// with parallel planes it is 0 without noise and at the noise level with it. (The textbook
// ratio sigma5 / sigma4 is reported too, but the noise in V is far from isotropic, so sigma5 can
// sit well below the noise in sigma4's direction even for parallel planes: it does not
// separate the cases and decides nothing.) Pixels are normalized to the image size first
// (Hartley), so the numbers do not depend on the image scale.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace camnet {

struct ZhangIntrinsics {
  // False when V b = 0 has no camera-like solution (B not positive definite, which happens for
  // degenerate or very noisy homographies); K is then meaningless.
  bool valid = false;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // [fx 0 cx; 0 fy cy; 0 0 1], pixels
  // Singular values of the normalized V, descending (sigma1 ... sigma5).
  Eigen::Matrix<double, 5, 1> singular_values = Eigen::Matrix<double, 5, 1>::Zero();
  // sigma4 / sigma1: the strength of the weakest constraint (0 for parallel, noise-free planes).
  double relative_sigma4 = 0.0;
  // sigma5 / sigma4, for reference only (see above).
  double null_space_ratio = 1.0;
  std::string message;  // why valid is false
};

// `H_image_plane`: one homography per planar view (pixels <- plane, any scale). `width` and
// `height` only normalize the pixels. Fewer than 2 homographies cannot reach rank 4 and give
// valid = false with relative_sigma4 = 0. Throws std::invalid_argument for a non-positive image
// size or a non-finite homography.
ZhangIntrinsics EstimateZhangIntrinsics(const std::vector<Eigen::Matrix3d>& H_image_plane,
                                        int width, int height);

}  // namespace camnet
