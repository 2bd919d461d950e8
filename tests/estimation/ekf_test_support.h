#pragma once
// Shared helpers for the EKF tests: random poses and covariances from a seeded generator,
// box-plus noise, and the independent reference computations (numeric Jacobians, chi-square
// quantiles) the tests compare against.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>

#include "camnet/core/relative_pose_measurement.h"
#include "camnet/estimation/ekf/ekf_truth.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/rpy.h"
#include "camnet/geometry/so3.h"
#include "test_support.h"

namespace camnet::ekf_testing {

using camnet::testing::Uniform;

// A standard-normal vector.
template <int N>
Eigen::Matrix<double, N, 1> Normal(std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = n01(rng);
  return v;
}

// A draw from N(0, C) for a positive semi-definite C (via LDL^T, so singular C is fine).
template <int N>
Eigen::Matrix<double, N, 1> SampleGaussian(const Eigen::Matrix<double, N, N>& C,
                                           std::mt19937_64& rng) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(C);
  const Eigen::Matrix<double, N, 1> sd = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * sd.cwiseProduct(Normal<N>(rng));
}

// A random symmetric positive definite N x N matrix with standard deviations in
// [sigma_lo, sigma_hi] and random correlations (eigenvalues bounded away from zero).
template <int N>
Eigen::Matrix<double, N, N> RandomCovariance(std::mt19937_64& rng, double sigma_lo,
                                             double sigma_hi) {
  Eigen::Matrix<double, N, N> A;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = Uniform(rng, -1.0, 1.0);
  const Eigen::HouseholderQR<Eigen::Matrix<double, N, N>> qr(A);
  const Eigen::Matrix<double, N, N> Q = qr.householderQ();
  Eigen::Matrix<double, N, 1> sd;
  for (int i = 0; i < N; ++i) sd[i] = Uniform(rng, sigma_lo, sigma_hi);
  const Eigen::Matrix<double, N, N> C = Q * sd.cwiseAbs2().asDiagonal() * Q.transpose();
  return 0.5 * (C + C.transpose());
}

inline Pose2 RandomPose2(std::mt19937_64& rng, double extent) {
  return Pose2{Uniform(rng, -extent, extent), Uniform(rng, -extent, extent),
               Uniform(rng, -std::numbers::pi, std::numbers::pi)};
}

// The xyz-rpy of a camera at p_world_cam whose optical axis (OpenCV z) points at
// p_world_target, with its x axis horizontal (no roll about the optical axis).
inline Vec6 CameraLookingAt(const Vec3& p_world_cam, const Vec3& p_world_target) {
  const Vec3 z = (p_world_target - p_world_cam).normalized();
  Vec3 x = z.cross(Vec3::UnitZ());
  if (x.norm() < 1e-9) x = Vec3::UnitX();
  x.normalize();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R << x, y, z;
  Vec6 c;
  c << p_world_cam, RpyFromRotation(R);
  return c;
}

// z = T_cam_robot [+] nu with nu ~ N(0, C).
inline RelativePoseMeasurement NoisyMeasurement(int cam, const Pose3& T_world_cam,
                                                const Pose2& T_world_robot, const Mat6& C,
                                                std::mt19937_64& rng) {
  RelativePoseMeasurement z;
  z.cam = cam;
  z.T_cam_robot = BoxPlus(Inverse(T_world_cam) * Lift(T_world_robot), SampleGaussian<6>(C, rng));
  z.covariance = C;
  return z;
}

// Central differences improved by one Richardson step (error O(h^4)): the derivative of f at
// zero along each coordinate. f maps an N-vector to an M-vector.
template <int M, int N, typename F>
Eigen::Matrix<double, M, N> NumericJacobian(const F& f, double h) {
  Eigen::Matrix<double, M, N> J;
  for (int k = 0; k < N; ++k) {
    auto central = [&](double step) {
      Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
      d[k] = step;
      const Eigen::Matrix<double, M, 1> plus = f(d);
      d[k] = -step;
      const Eigen::Matrix<double, M, 1> minus = f(d);
      return Eigen::Matrix<double, M, 1>((plus - minus) / (2.0 * step));
    };
    J.col(k) = (4.0 * central(0.5 * h) - central(h)) / 3.0;
  }
  return J;
}

// Worst row-wise relative difference max_i |A_i - B_i| / |B_i| (rows of B that are zero are
// compared against the norm of the whole of B instead): each output coordinate is checked as
// strictly as the largest, whatever its units.
template <typename A, typename B>
double WorstRowRelativeError(const Eigen::MatrixBase<A>& analytic,
                             const Eigen::MatrixBase<B>& reference) {
  double worst = 0.0;
  const double floor = 1e-12 * reference.norm();
  for (int i = 0; i < reference.rows(); ++i) {
    const double scale = std::max(reference.row(i).norm(), floor);
    worst = std::max(worst, (analytic.row(i) - reference.row(i)).norm() / scale);
  }
  return worst;
}

// Difference of two xyz-rpy vectors with the angles wrapped.
inline Vec6 XyzRpyDifference(const Vec6& a, const Vec6& b) {
  Vec6 d = a - b;
  for (int i = 3; i < 6; ++i) d[i] = WrapAngle(d[i]);
  return d;
}

// Wilson-Hilferty approximation of the p-quantile of chi-square with k degrees of freedom;
// relative error below 1e-3 for k >= 50, which is far finer than the bands it sets.
inline double Chi2Quantile(double p, double k) {
  // Standard-normal quantile by bisection on erfc, exact to the bisection tolerance.
  double lo = -10.0;
  double hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
    (cdf < p ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

// The truth an ideal EKF reads (EkfTruth), from tables: the robot's pose holds from its time
// stamp until the next one.
class MapTruth final : public EkfTruth {
 public:
  std::map<std::int64_t, Pose2> robot;
  std::map<int, Pose3> cameras;
  Pose2 RobotAt(std::int64_t t_ns) const override {
    auto it = robot.upper_bound(t_ns);
    if (it == robot.begin()) throw std::out_of_range("no pose");
    return std::prev(it)->second;
  }
  Pose3 CameraPose(int cam) const override { return cameras.at(cam); }
};

}  // namespace camnet::ekf_testing
