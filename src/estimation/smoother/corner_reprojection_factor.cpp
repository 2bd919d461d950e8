#include "camnet/estimation/smoother/corner_reprojection_factor.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <cmath>

#include "camnet/estimation/smoother/parameter_blocks.h"

namespace camnet {
namespace {

using RowMat27 = Eigen::Matrix<double, 2, kPose3BlockSize, Eigen::RowMajor>;
using RowMat23 = Eigen::Matrix<double, 2, kPose2BlockSize, Eigen::RowMajor>;
using RowMat29 = Eigen::Matrix<double, 2, kNumIntrinsics, Eigen::RowMajor>;

Mat3 Skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

class AnalyticCornerCost final
    : public ceres::SizedCostFunction<CornerReprojectionFactor::kResidualSize, kPose3BlockSize,
                                      kPose2BlockSize, kNumIntrinsics> {
 public:
  explicit AnalyticCornerCost(const CornerReprojectionFactor& factor) : factor_(factor) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    return factor_.EvaluateWithJacobians(parameters[0], parameters[1], parameters[2], residuals,
                                         jacobians != nullptr ? jacobians[0] : nullptr,
                                         jacobians != nullptr ? jacobians[1] : nullptr,
                                         jacobians != nullptr ? jacobians[2] : nullptr);
  }

 private:
  const CornerReprojectionFactor factor_;
};

}  // namespace

bool CornerReprojectionFactor::EvaluateWithJacobians(const double* camera, const double* robot,
                                                     const double* intrinsics, double* residual,
                                                     double* J_camera, double* J_robot,
                                                     double* J_intrinsics) const {
  // p_world = Rz(θ) p_robot + (x, y, 0).
  const double c = std::cos(robot[2]), s = std::sin(robot[2]);
  const Vec3 rotated(c * p_robot_.x() - s * p_robot_.y(), s * p_robot_.x() + c * p_robot_.y(),
                     p_robot_.z());
  const Vec3 p_world = rotated + Vec3(robot[0], robot[1], 0.0);
  // p_cam = f(q, v) = v − 2w (u × v) + 2 u × (u × v) with v = p_world − t and q = (u, w): the
  // rotation by q's conjugate as Eigen computes it (R(q)ᵀ v for a unit q).
  const Eigen::Map<const Vec3> t(camera);
  const Eigen::Map<const Vec3> u(camera + 3);
  const double w = camera[6];
  const Vec3 v = p_world - t;
  const Vec3 u_x_v = u.cross(v);
  const Vec3 p_cam = v - 2.0 * w * u_x_v + 2.0 * u.cross(u_x_v);

  // CameraModel's double projection has the closed-form Jacobians (the image size is unused).
  CameraModel model;
  model.params = Eigen::Map<const IntrinsicsVector>(intrinsics);
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> A;               // d uv / d p_cam
  Eigen::Matrix<double, 2, kNumIntrinsics> B;  // d uv / d intrinsics
  const bool want_point = J_camera != nullptr || J_robot != nullptr;
  if (!model.Project(p_cam, &uv, want_point ? &A : nullptr,
                     J_intrinsics != nullptr ? &B : nullptr)) {
    return false;
  }
  const Vec2 e = uv - uv_observed_;
  Eigen::Map<Vec2> r(residual);
  r = sqrt_information_ * e;
  if (!want_point && J_intrinsics == nullptr) return true;

  if (want_point) {
    const Eigen::Matrix<double, 2, 3> UA = sqrt_information_ * A;
    // d p_cam / d v = M = I − 2w[u]× + 2[u]×², the same matrix applied to v.
    const Mat3 Su = Skew(u);
    const Mat3 M = Mat3::Identity() - 2.0 * w * Su + 2.0 * Su * Su;
    const Eigen::Matrix<double, 2, 3> UAM = UA * M;
    if (J_camera != nullptr) {
      Eigen::Map<RowMat27> J(J_camera);
      J.leftCols<3>() = -UAM;  // d p_cam / d t = −M
      // d p_cam / d u = 2w[v]× − 2[u × v]× − 2[u]×[v]×; d p_cam / d w = −2 u × v.
      const Mat3 Sv = Skew(v);
      J.block<2, 3>(0, 3) = UA * (2.0 * w * Sv - 2.0 * Skew(u_x_v) - 2.0 * Su * Sv);
      J.col(6) = UA * (-2.0 * u_x_v);
    }
    if (J_robot != nullptr) {
      // d p_world / d(x, y, θ) = [e_x, e_y, e_z × Rz(θ) p_robot].
      Eigen::Map<RowMat23> J(J_robot);
      J.col(0) = UAM.col(0);
      J.col(1) = UAM.col(1);
      J.col(2) = UAM * Vec3(-rotated.y(), rotated.x(), 0.0);
    }
  }
  if (J_intrinsics != nullptr) {
    Eigen::Map<RowMat29> J(J_intrinsics);
    J = sqrt_information_ * B;
  }
  return true;
}

ceres::CostFunction* CornerReprojectionFactor::Create(const Vec3& p_robot, const Vec2& uv_observed,
                                                      const Mat2& sqrt_information) {
  return new AnalyticCornerCost(CornerReprojectionFactor(p_robot, uv_observed, sqrt_information));
}

ceres::CostFunction* CornerReprojectionFactor::CreateAutoDiff(const Vec3& p_robot,
                                                              const Vec2& uv_observed,
                                                              const Mat2& sqrt_information) {
  return new ceres::AutoDiffCostFunction<CornerReprojectionFactor, kResidualSize, kPose3BlockSize,
                                         kPose2BlockSize, kNumIntrinsics>(
      new CornerReprojectionFactor(p_robot, uv_observed, sqrt_information));
}

}  // namespace camnet
