#pragma once
// Pinhole camera with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3), no skew, and an
// image size. Camera frame and pixels follow OpenCV: x right, y down, z forward; pixel centres on
// integers. The projection is templated so Ceres can differentiate it with Jets; the double
// version also returns analytic Jacobians for the EKF.

#include <Eigen/Core>

namespace camnet {

// Parameter vector order, fixed for the whole project (Ceres blocks, covariances, YAML):
// [fx, fy, cx, cy, k1, k2, p1, p2, k3]
inline constexpr int kNumIntrinsics = 9;
using IntrinsicsVector = Eigen::Matrix<double, kNumIntrinsics, 1>;
using DistortionVector = Eigen::Matrix<double, 5, 1>;  // k1 k2 p1 p2 k3 (OpenCV order)

// Indices into IntrinsicsVector, so code reads params[kIndexK1] rather than params[4].
inline constexpr int kIndexFx = 0;
inline constexpr int kIndexFy = 1;
inline constexpr int kIndexCx = 2;
inline constexpr int kIndexCy = 3;
inline constexpr int kIndexK1 = 4;
inline constexpr int kIndexK2 = 5;
inline constexpr int kIndexP1 = 6;
inline constexpr int kIndexP2 = 7;
inline constexpr int kIndexK3 = 8;

struct CameraModel {
  int width = 0;   // image width in pixels
  int height = 0;  // image height in pixels
  IntrinsicsVector params = IntrinsicsVector::Zero();

  double fx() const { return params[kIndexFx]; }
  double fy() const { return params[kIndexFy]; }
  double cx() const { return params[kIndexCx]; }
  double cy() const { return params[kIndexCy]; }

  // Camera matrix [fx 0 cx; 0 fy cy; 0 0 1].
  Eigen::Matrix3d K() const;
  // k1 k2 p1 p2 k3, the order cv::projectPoints expects.
  DistortionVector Distortion() const;

  // Builds a model from an OpenCV-style camera matrix and distortion vector. Throws
  // std::invalid_argument if K has skew or a malformed last row.
  static CameraModel FromKD(int width, int height, const Eigen::Matrix3d& K,
                            const DistortionVector& d);

  // Distorts normalized coordinates (x/z, y/z) into distorted normalized coordinates, exactly
  // as OpenCV: r² = x²+y², radial = 1 + k1 r² + k2 r⁴ + k3 r⁶,
  // x'' = x·radial + 2p1xy + p2(r²+2x²), y'' = y·radial + p1(r²+2y²) + 2p2xy.
  // `params` is the full intrinsics block (only the distortion entries are read).
  template <typename T>
  static void Distort(const T* params, const T* xy, T* xy_distorted);

  // Projects a point in the camera frame to pixels. Returns false (uv untouched) when
  // p_cam.z <= 0 (or is NaN). Works for double and ceres::Jet.
  template <typename T>
  static bool Project(const T* params, const T* p_cam, T* uv);

  // Double projection with optional analytic Jacobians: d(uv)/d(p_cam) (2x3) and
  // d(uv)/d(params) (2x9, order as IntrinsicsVector). Returns false (outputs untouched) when
  // p_cam.z <= 0.
  bool Project(const Eigen::Vector3d& p_cam, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J_point = nullptr,
               Eigen::Matrix<double, 2, kNumIntrinsics>* J_params = nullptr) const;

  // Distorts normalized coordinates with this model's coefficients; d(distorted)/d(xy) on request.
  Eigen::Vector2d DistortNormalized(const Eigen::Vector2d& xy,
                                    Eigen::Matrix2d* J_xy = nullptr) const;

  // Inverts Project up to depth: the normalized coordinates (x/z, y/z) whose projection is `uv`.
  // Solved by Newton iteration on the distortion; throws std::runtime_error if it does not
  // converge (strong distortion far outside the image can make the map non-invertible).
  Eigen::Vector2d UndistortToNormalized(const Eigen::Vector2d& uv) const;
  // The unit-depth ray (x/z, y/z, 1) through pixel `uv`.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv) const;

  // True when uv lies inside the image shrunk by margin_px on every side. OpenCV convention:
  // pixel centres on integers, so the image spans u in [-0.5, width-0.5], v in [-0.5, height-0.5].
  bool InImage(const Eigen::Vector2d& uv, double margin_px = 0.0) const;

  // Throws std::invalid_argument naming what is wrong: width/height <= 0, fx/fy <= 0, or any
  // non-finite parameter.
  void Validate() const;
};

template <typename T>
void CameraModel::Distort(const T* params, const T* xy, T* xy_distorted) {
  const T& x = xy[0];
  const T& y = xy[1];
  const T& k1 = params[kIndexK1];
  const T& k2 = params[kIndexK2];
  const T& p1 = params[kIndexP1];
  const T& p2 = params[kIndexP2];
  const T& k3 = params[kIndexK3];
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
  const T two_xy = T(2) * x * y;
  xy_distorted[0] = x * radial + p1 * two_xy + p2 * (r2 + T(2) * x * x);
  xy_distorted[1] = y * radial + p1 * (r2 + T(2) * y * y) + p2 * two_xy;
}

template <typename T>
bool CameraModel::Project(const T* params, const T* p_cam, T* uv) {
  // Written as !(z > 0) so a NaN depth is rejected too.
  if (!(p_cam[2] > T(0))) return false;
  const T inv_z = T(1) / p_cam[2];
  const T xy[2] = {p_cam[0] * inv_z, p_cam[1] * inv_z};
  T xy_d[2];
  Distort(params, xy, xy_d);
  uv[0] = params[kIndexFx] * xy_d[0] + params[kIndexCx];
  uv[1] = params[kIndexFy] * xy_d[1] + params[kIndexCy];
  return true;
}

}  // namespace camnet
