#include "camnet/calib/homography.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <string>

namespace camnet {

Eigen::Matrix3d EstimateHomography(const std::vector<Eigen::Vector2d>& points_plane,
                                   const std::vector<Eigen::Vector2d>& pixels) {
  if (points_plane.size() != pixels.size()) {
    throw std::invalid_argument("EstimateHomography: " + std::to_string(points_plane.size()) +
                                " plane points but " + std::to_string(pixels.size()) + " pixels");
  }
  if (points_plane.size() < 4) {
    throw std::invalid_argument("EstimateHomography: need at least 4 points, got " +
                                std::to_string(points_plane.size()));
  }
  std::vector<cv::Point2d> src, dst;
  src.reserve(points_plane.size());
  dst.reserve(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    src.emplace_back(points_plane[i].x(), points_plane[i].y());
    dst.emplace_back(pixels[i].x(), pixels[i].y());
  }
  // Method 0: least squares on all points (normalized DLT, then LM on the reprojection error).
  const cv::Mat H_cv = cv::findHomography(src, dst, 0);
  if (H_cv.empty()) {
    throw std::runtime_error("EstimateHomography: no homography fits these " +
                             std::to_string(pixels.size()) + " points (degenerate layout?)");
  }
  Eigen::Matrix3d H;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) H(r, c) = H_cv.at<double>(r, c);
  }
  if (!H.allFinite()) throw std::runtime_error("EstimateHomography: non-finite homography");
  if (std::abs(H(2, 2)) > 1e-12 * H.norm()) {
    H /= H(2, 2);
  } else {
    H /= H.norm();
  }
  return H;
}

Eigen::Isometry3d PoseFromHomography(const Eigen::Matrix3d& K, const Eigen::Matrix3d& H) {
  const Eigen::Matrix3d K_inv = K.inverse();
  const Eigen::Vector3d a1 = K_inv * H.col(0);
  const Eigen::Vector3d a2 = K_inv * H.col(1);
  const Eigen::Vector3d a3 = K_inv * H.col(2);
  // Both columns should have the same norm; averaging splits the noise between them.
  double lambda = 2.0 / (a1.norm() + a2.norm());
  if (lambda * a3.z() < 0.0) lambda = -lambda;
  Eigen::Matrix3d R0;
  R0.col(0) = lambda * a1;
  R0.col(1) = lambda * a2;
  R0.col(2) = R0.col(0).cross(R0.col(1));
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R0, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0.0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) = -U.col(2);
    R = U * svd.matrixV().transpose();
  }
  Eigen::Isometry3d T_cam_plane = Eigen::Isometry3d::Identity();
  T_cam_plane.linear() = R;
  T_cam_plane.translation() = lambda * a3;
  return T_cam_plane;
}

}  // namespace camnet
