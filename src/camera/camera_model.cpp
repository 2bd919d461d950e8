#include "camnet/camera/camera_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "camnet/core/limits.h"

namespace camnet {

Eigen::Matrix3d CameraModel::K() const {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = fx();
  K(1, 1) = fy();
  K(0, 2) = cx();
  K(1, 2) = cy();
  return K;
}

DistortionVector CameraModel::Distortion() const { return params.segment<5>(kIndexK1); }

CameraModel CameraModel::FromKD(int width, int height, const Eigen::Matrix3d& K,
                                const DistortionVector& d) {
  if (K(0, 1) != 0.0 || K(1, 0) != 0.0) {
    std::ostringstream msg;
    msg << "CameraModel::FromKD: camera matrix has skew or off-diagonal terms (K(0,1) = " << K(0, 1)
        << ", K(1,0) = " << K(1, 0) << "); the model has no skew";
    throw std::invalid_argument(msg.str());
  }
  if (K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    std::ostringstream msg;
    msg << "CameraModel::FromKD: camera matrix last row must be [0 0 1], got [" << K(2, 0) << " "
        << K(2, 1) << " " << K(2, 2) << "]";
    throw std::invalid_argument(msg.str());
  }
  CameraModel camera;
  camera.width = width;
  camera.height = height;
  camera.params << K(0, 0), K(1, 1), K(0, 2), K(1, 2), d;
  return camera;
}

Eigen::Vector2d CameraModel::DistortNormalized(const Eigen::Vector2d& xy,
                                               Eigen::Matrix2d* J_xy) const {
  Eigen::Vector2d xy_d;
  Distort(params.data(), xy.data(), xy_d.data());
  if (J_xy != nullptr) {
    const double x = xy.x(), y = xy.y();
    const double k1 = params[kIndexK1], k2 = params[kIndexK2], k3 = params[kIndexK3];
    const double p1 = params[kIndexP1], p2 = params[kIndexP2];
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    // d(radial)/d(r²); d(r²)/dx = 2x, d(r²)/dy = 2y.
    const double dradial_dr2 = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);
    const double cross = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J_xy)(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
    (*J_xy)(0, 1) = cross;
    (*J_xy)(1, 0) = cross;
    (*J_xy)(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return xy_d;
}

bool CameraModel::Project(const Eigen::Vector3d& p_cam, Eigen::Vector2d* uv,
                          Eigen::Matrix<double, 2, 3>* J_point,
                          Eigen::Matrix<double, 2, kNumIntrinsics>* J_params) const {
  if (!(p_cam.z() > 0.0)) return false;
  const double inv_z = 1.0 / p_cam.z();
  const Eigen::Vector2d xy(p_cam.x() * inv_z, p_cam.y() * inv_z);
  Eigen::Matrix2d J_distort;
  const Eigen::Vector2d xy_d = DistortNormalized(xy, J_point != nullptr ? &J_distort : nullptr);
  if (uv != nullptr) *uv = Eigen::Vector2d(fx() * xy_d.x() + cx(), fy() * xy_d.y() + cy());

  if (J_point != nullptr) {
    // uv = F · D(N(p)) + c, with N(p) = (X/Z, Y/Z) and F = diag(fx, fy).
    Eigen::Matrix<double, 2, 3> J_normalize;
    J_normalize << inv_z, 0.0, -xy.x() * inv_z, 0.0, inv_z, -xy.y() * inv_z;
    *J_point = Eigen::Vector2d(fx(), fy()).asDiagonal() * J_distort * J_normalize;
  }
  if (J_params != nullptr) {
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double r4 = r2 * r2;
    const double r6 = r4 * r2;
    J_params->setZero();
    (*J_params)(0, kIndexFx) = xy_d.x();
    (*J_params)(1, kIndexFy) = xy_d.y();
    (*J_params)(0, kIndexCx) = 1.0;
    (*J_params)(1, kIndexCy) = 1.0;
    (*J_params)(0, kIndexK1) = fx() * x * r2;
    (*J_params)(1, kIndexK1) = fy() * y * r2;
    (*J_params)(0, kIndexK2) = fx() * x * r4;
    (*J_params)(1, kIndexK2) = fy() * y * r4;
    (*J_params)(0, kIndexK3) = fx() * x * r6;
    (*J_params)(1, kIndexK3) = fy() * y * r6;
    (*J_params)(0, kIndexP1) = fx() * 2.0 * x * y;
    (*J_params)(1, kIndexP1) = fy() * (r2 + 2.0 * y * y);
    (*J_params)(0, kIndexP2) = fx() * (r2 + 2.0 * x * x);
    (*J_params)(1, kIndexP2) = fy() * 2.0 * x * y;
  }
  return true;
}

bool CameraModel::InImage(const Eigen::Vector2d& uv, double margin_px) const {
  return uv.x() >= -0.5 + margin_px && uv.x() <= width - 0.5 - margin_px &&
         uv.y() >= -0.5 + margin_px && uv.y() <= height - 0.5 - margin_px;
}

void CameraModel::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("CameraModel: " + what); };
  if (width <= 0 || height <= 0 || width > limits::kMaxImageSide ||
      height > limits::kMaxImageSide) {
    fail("image size must be positive and at most " + std::to_string(limits::kMaxImageSide) +
         " px a side, got " + std::to_string(width) + "x" + std::to_string(height));
  }
  static const char* const kNames[kNumIntrinsics] = {"fx", "fy", "cx", "cy", "k1",
                                                     "k2", "p1", "p2", "k3"};
  for (int i = 0; i < kNumIntrinsics; ++i) {
    if (!std::isfinite(params[i])) fail(std::string(kNames[i]) + " is not finite");
  }
  if (fx() <= 0.0) fail("fx must be positive, got " + std::to_string(fx()));
  if (fy() <= 0.0) fail("fy must be positive, got " + std::to_string(fy()));
}

}  // namespace camnet
