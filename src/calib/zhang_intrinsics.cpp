#include "camnet/calib/zhang_intrinsics.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace camnet {
namespace {

// The row v_ij with h_i^T B h_j = v_ij . b for b = (B11, B22, B13, B23, B33) and B12 = 0.
Eigen::Matrix<double, 1, 5> ConstraintRow(const Eigen::Matrix3d& H, int i, int j) {
  Eigen::Matrix<double, 1, 5> v;
  v << H(0, i) * H(0, j), H(1, i) * H(1, j), H(0, i) * H(2, j) + H(2, i) * H(0, j),
      H(1, i) * H(2, j) + H(2, i) * H(1, j), H(2, i) * H(2, j);
  return v;
}

}  // namespace

ZhangIntrinsics EstimateZhangIntrinsics(const std::vector<Eigen::Matrix3d>& H_image_plane,
                                        int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("EstimateZhangIntrinsics: image size " + std::to_string(width) +
                                "x" + std::to_string(height) + " is not positive");
  }
  // Pixels -> roughly [-1, 1]: N = [1/s 0 -w/2s; 0 1/s -h/2s; 0 0 1], K' = N K.
  const double s = 0.5 * std::max(width, height);
  Eigen::Matrix3d N;
  N << 1.0 / s, 0.0, -0.5 * width / s, 0.0, 1.0 / s, -0.5 * height / s, 0.0, 0.0, 1.0;

  // At least 5 rows so the SVD always reports 5 singular values (missing rank shows as zeros).
  const int rows = std::max<int>(5, 2 * static_cast<int>(H_image_plane.size()));
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(rows, 5);
  for (std::size_t k = 0; k < H_image_plane.size(); ++k) {
    if (!H_image_plane[k].allFinite()) {
      throw std::invalid_argument("EstimateZhangIntrinsics: homography " + std::to_string(k) +
                                  " is not finite");
    }
    Eigen::Matrix3d Hn = N * H_image_plane[k];
    Hn /= Hn.norm();
    V.row(2 * k) = ConstraintRow(Hn, 0, 1);
    V.row(2 * k + 1) = ConstraintRow(Hn, 0, 0) - ConstraintRow(Hn, 1, 1);
  }

  ZhangIntrinsics out;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(V, Eigen::ComputeFullV);
  out.singular_values = svd.singularValues().head<5>();
  const double s1 = out.singular_values[0];
  const double s4 = out.singular_values[3];
  const double s5 = out.singular_values[4];
  out.relative_sigma4 = s1 > 0.0 ? s4 / s1 : 0.0;
  out.null_space_ratio = s4 > 0.0 ? s5 / s4 : 1.0;
  if (H_image_plane.size() < 2) {
    out.message = "Zhang: " + std::to_string(H_image_plane.size()) +
                  " planar view(s) give fewer than the 4 constraints the intrinsics need";
    return out;
  }

  Eigen::Matrix<double, 5, 1> b = svd.matrixV().col(4);
  if (b[0] < 0.0) b = -b;
  const double B11 = b[0], B22 = b[1], B13 = b[2], B23 = b[3], B33 = b[4];
  if (!(B11 > 0.0) || !(B22 > 0.0)) {
    out.message = "Zhang: the image of the absolute conic is not positive definite (B11, B22 = " +
                  std::to_string(B11) + ", " + std::to_string(B22) + ")";
    return out;
  }
  const double cx_n = -B13 / B11;
  const double cy_n = -B23 / B22;
  const double lambda = B33 - B13 * B13 / B11 - B23 * B23 / B22;
  if (!(lambda > 0.0)) {
    out.message = "Zhang: the image of the absolute conic is not positive definite (lambda = " +
                  std::to_string(lambda) + ")";
    return out;
  }
  const double fx_n = std::sqrt(lambda / B11);
  const double fy_n = std::sqrt(lambda / B22);
  out.K << s * fx_n, 0.0, s * cx_n + 0.5 * width, 0.0, s * fy_n, s * cy_n + 0.5 * height, 0.0, 0.0,
      1.0;
  out.valid = out.K.allFinite();
  if (!out.valid) out.message = "Zhang: non-finite intrinsics";
  return out;
}

}  // namespace camnet
