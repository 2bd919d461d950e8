#include "camnet/estimation/smoother/parameter_blocks.h"

#include <ceres/manifold.h>

#include <Eigen/Geometry>
#include <cmath>

#include "camnet/estimation/smoother/factor_math.h"

namespace camnet {
namespace {

using RowMajor76 = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;
using RowMajor67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;

// Exp of a rotation vector as a unit quaternion, without going through a rotation matrix (a
// matrix round trip would cost accuracy in every step).
Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-8) {
    // sin(a/2)/a = 1/2 - a²/48 + ...: second order is exact to double precision here.
    const Eigen::Vector3d v = (0.5 - angle * angle / 48.0) * w;
    return Eigen::Quaterniond(1.0 - angle * angle / 8.0, v.x(), v.y(), v.z()).normalized();
  }
  const Eigen::Vector3d v = (std::sin(0.5 * angle) / angle) * w;
  return Eigen::Quaterniond(std::cos(0.5 * angle), v.x(), v.y(), v.z());
}

// (x, y, theta) with additive updates and theta kept in (-pi, pi].
class Pose2Manifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPose2BlockSize; }
  int TangentSize() const override { return kPose2BlockSize; }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    x_plus_delta[0] = x[0] + delta[0];
    x_plus_delta[1] = x[1] + delta[1];
    x_plus_delta[2] = WrapAngle(x[2] + delta[2]);
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix3d> out(jacobian);
    out.setIdentity();
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    y_minus_x[0] = y[0] - x[0];
    y_minus_x[1] = y[1] - x[1];
    y_minus_x[2] = WrapAngle(y[2] - x[2]);
    return true;
  }
  bool MinusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix3d> out(jacobian);
    out.setIdentity();
    return true;
  }
};

// [t, q] with T [+] (dt, dphi) = (t + dt, Exp(dphi) R): q <- Exp(dphi) * q.
class Pose3Manifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPose3BlockSize; }
  int TangentSize() const override { return kPoseTangentSize; }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::Vector3d> t(x), dt(delta), dphi(delta + 3);
    const Eigen::Map<const Eigen::Quaterniond> q(x + 3);
    Eigen::Map<Eigen::Vector3d> t_plus(x_plus_delta);
    Eigen::Map<Eigen::Quaterniond> q_plus(x_plus_delta + 3);
    t_plus = t + dt;
    q_plus = (QuaternionExp(dphi) * q).normalized();
    return true;
  }

  // d(Exp(d) * q)/dd at d = 0 is half of the quaternion product's matrix (Exp(d) ~ [1, d/2]).
  bool PlusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<RowMajor76> J(jacobian);
    J.setZero();
    J.topLeftCorner<3, 3>().setIdentity();
    J.bottomRightCorner<4, 3>() = 0.5 * QuaternionProductMatrix(x + 3);
    return true;
  }

  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const Eigen::Map<const Eigen::Vector3d> t_y(y), t_x(x);
    const Eigen::Map<const Eigen::Quaterniond> q_y(y + 3), q_x(x + 3);
    Eigen::Map<Eigen::Vector3d> dt(y_minus_x), dphi(y_minus_x + 3);
    dt = t_y - t_x;
    dphi = factor_math::RotationVectorFromQuaternion<double>((q_y * q_x.conjugate()).normalized());
    return true;
  }

  // Log(y q⁻¹) ~ 2 vec(y q⁻¹) near y = q: twice the transpose of the product matrix, so that
  // MinusJacobian * PlusJacobian = I.
  bool MinusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<RowMajor67> J(jacobian);
    J.setZero();
    J.topLeftCorner<3, 3>().setIdentity();
    J.bottomRightCorner<3, 4>() = 2.0 * QuaternionProductMatrix(x + 3).transpose();
    return true;
  }

 private:
  // d(p * q)/d(vec p) at p = identity, rows in Eigen's (x, y, z, w) order.
  static Eigen::Matrix<double, 4, 3> QuaternionProductMatrix(const double* q) {
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    Eigen::Matrix<double, 4, 3> m;
    m << w, z, -y,  //
        -z, w, x,   //
        y, -x, w,   //
        -x, -y, -z;
    return m;
  }
};

}  // namespace

Pose2Block ToBlock(const Pose2& pose) { return {pose.x, pose.y, pose.theta}; }

Pose2 Pose2FromBlock(const double* block) { return Pose2{block[0], block[1], WrapAngle(block[2])}; }

Pose3Block ToBlock(const Pose3& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d& t = pose.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

Pose3 Pose3FromBlock(const double* block) {
  Pose3 pose = Pose3::Identity();
  pose.translation() = Eigen::Map<const Eigen::Vector3d>(block);
  pose.linear() = Eigen::Map<const Eigen::Quaterniond>(block + 3).normalized().toRotationMatrix();
  return pose;
}

ceres::Manifold* NewPose2Manifold() { return new Pose2Manifold(); }
ceres::Manifold* NewPose3Manifold() { return new Pose3Manifold(); }

}  // namespace camnet
