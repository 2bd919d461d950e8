#pragma once
// Shared helpers for the geometry tests: seeded random draws and a central
// difference Jacobian that perturbs and differences through caller-given
// plus/minus operations, so each test states the convention it checks.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>
#include <random>

#include "camnet/geometry/types.h"
#include "test_support.h"

namespace camnet::testing {

inline constexpr double kPi = std::numbers::pi;
// Central-difference step: truncation ~h^2, round-off ~1e-16/h, both << 1e-6.
inline constexpr double kNumericStep = 1e-6;
// How many random points each Jacobian test visits.
inline constexpr int kRandomPoints = 200;

inline Vec3 UniformVec3(std::mt19937_64& rng, double lo, double hi) {
  return Vec3(Uniform(rng, lo, hi), Uniform(rng, lo, hi), Uniform(rng, lo, hi));
}

// A rotation uniform on SO(3) (normalized Gaussian quaternion), drawn without
// going through the code under test.
inline Mat3 RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// A rotation vector with a uniformly drawn axis and angle in [min_angle, max_angle].
inline Vec3 RandomRotationVector(std::mt19937_64& rng, double min_angle, double max_angle) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
  return Uniform(rng, min_angle, max_angle) * axis;
}

inline Pose3 RandomPose3(std::mt19937_64& rng, double max_translation = 5.0) {
  Pose3 T = Pose3::Identity();
  T.linear() = RandomRotation(rng);
  T.translation() = UniformVec3(rng, -max_translation, max_translation);
  return T;
}

// d f(x [+] d) [-] f(x) / d d at d = 0, by central differences.
//   plus(x, d) -> X, f(X) -> Y, minus(y1, y0) -> Eigen vector of size M.
template <int M, int N, typename X, typename F, typename Plus, typename Minus>
Eigen::Matrix<double, M, N> NumericJacobian(const X& x, F f, Plus plus, Minus minus,
                                            double h = kNumericStep) {
  const auto y0 = f(x);
  Eigen::Matrix<double, M, N> J;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
    d(i) = h;
    const Eigen::Matrix<double, M, 1> up = minus(f(plus(x, d)), y0);
    const Eigen::Matrix<double, M, 1> down = minus(f(plus(x, -d)), y0);
    J.col(i) = (up - down) / (2.0 * h);
  }
  return J;
}

// |analytic - numeric| <= tol * max(1, |numeric|) in the Frobenius norm.
template <typename A, typename B>
::testing::AssertionResult JacobianNear(const A& analytic, const B& numeric, double tol = 1e-6) {
  const double err = (analytic - numeric).norm();
  const double scale = std::max(1.0, numeric.norm());
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "relative error " << err / scale << " > " << tol << "\nanalytic:\n"
         << analytic << "\nnumeric:\n"
         << numeric;
}

// max |a - b| over the entries, for matrices and vectors.
template <typename A, typename B>
double MaxAbsDiff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace camnet::testing
