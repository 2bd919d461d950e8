#pragma once
// Shared helpers for the smoother factor tests: seeded random states, random non-diagonal
// information matrices, and tangent-space Jacobians of a Ceres cost function — the one
// Ceres computes (ambient Jacobian times the block manifold's PlusJacobian) and a central
// difference taken through camnet's geometry BoxPlus, independent of the manifold code.

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/types.h"
#include "test_support.h"

namespace camnet::testing {

inline constexpr double kPi = std::numbers::pi;

inline Vec3 RandomUnitVector(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// A rotation uniform on SO(3) (normalized Gaussian quaternion).
inline Mat3 RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

inline Pose3 RandomPose3(std::mt19937_64& rng, double max_translation = 5.0) {
  Pose3 T = Pose3::Identity();
  T.linear() = RandomRotation(rng);
  for (int k = 0; k < 3; ++k) T.translation()[k] = Uniform(rng, -max_translation, max_translation);
  return T;
}

inline Pose2 RandomPose2(std::mt19937_64& rng, double max_translation = 5.0) {
  return Pose2{Uniform(rng, -max_translation, max_translation),
               Uniform(rng, -max_translation, max_translation), Uniform(rng, -kPi, kPi)};
}

// A small random SE(3) perturbation: translation up to `t` per axis, rotation angle up to `a`.
inline Vec6 RandomTangent(std::mt19937_64& rng, double t, double a) {
  Vec6 xi;
  for (int k = 0; k < 3; ++k) xi[k] = Uniform(rng, -t, t);
  xi.tail<3>() = Uniform(rng, 0.0, a) * RandomUnitVector(rng);
  return xi;
}

// A symmetric positive definite matrix with strong off-diagonal terms and a condition number
// of a few hundred at most: A Aᵀ + I/10 with A's entries uniform in [-1, 1], times `scale`.
template <int N>
Eigen::Matrix<double, N, N> RandomSpd(std::mt19937_64& rng, double scale = 1.0) {
  Eigen::Matrix<double, N, N> A;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) A(r, c) = Uniform(rng, -1.0, 1.0);
  return scale * (A * A.transpose() + 0.1 * Eigen::Matrix<double, N, N>::Identity());
}

// One parameter block of a cost function and how its tangent is perturbed.
struct Block {
  enum class Kind { kPose2, kPose3, kEuclidean };
  Kind kind;
  std::vector<double> values;

  static Block FromPose2(const Pose2& p) {
    const Pose2Block b = ToBlock(p);
    return {Kind::kPose2, {b.begin(), b.end()}};
  }
  static Block FromPose3(const Pose3& T) {
    const Pose3Block b = ToBlock(T);
    return {Kind::kPose3, {b.begin(), b.end()}};
  }
  static Block FromVector(const Eigen::VectorXd& v) {
    return {Kind::kEuclidean, {v.data(), v.data() + v.size()}};
  }
  int TangentSize() const {
    return kind == Kind::kPose3 ? kPoseTangentSize : static_cast<int>(values.size());
  }
  // The block moved by `delta` along the geometry module's convention: camnet's BoxPlus for
  // SE(3) (t + dt, Exp(dphi) R), plain addition for (x, y, theta) and Euclidean blocks.
  Block Plus(const Eigen::VectorXd& delta) const {
    Block out = *this;
    if (kind == Kind::kPose3) {
      const Pose3 T = BoxPlus(Pose3FromBlock(values.data()), Vec6(delta));
      const Pose3Block b = ToBlock(T);
      out.values.assign(b.begin(), b.end());
      // Keep the quaternion in the original's hemisphere so differences are continuous.
      double dot = 0.0;
      for (int k = 3; k < 7; ++k) dot += out.values[k] * values[k];
      if (dot < 0.0)
        for (int k = 3; k < 7; ++k) out.values[k] = -out.values[k];
    } else {
      for (int k = 0; k < delta.size(); ++k) out.values[k] += delta[k];
    }
    return out;
  }
};

// Residual of `cost` at `blocks`; EXPECTs that the evaluation succeeds.
inline Eigen::VectorXd Residual(const ceres::CostFunction& cost, std::vector<Block> blocks) {
  std::vector<double*> parameters;
  for (Block& b : blocks) parameters.push_back(b.values.data());
  Eigen::VectorXd r(cost.num_residuals());
  EXPECT_TRUE(cost.Evaluate(parameters.data(), r.data(), nullptr));
  return r;
}

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Ceres' Jacobian of block k mapped to the tangent: J_ambient * PlusJacobian of the block's
// manifold (identity for Euclidean blocks).
inline RowMatrix CeresTangentJacobian(const ceres::CostFunction& cost, std::vector<Block> blocks,
                                      int k) {
  const int m = cost.num_residuals();
  std::vector<double*> parameters;
  std::vector<RowMatrix> ambient;
  for (Block& b : blocks) {
    parameters.push_back(b.values.data());
    ambient.emplace_back(m, static_cast<int>(b.values.size()));
  }
  std::vector<double*> jacobians;
  for (RowMatrix& J : ambient) jacobians.push_back(J.data());
  Eigen::VectorXd r(m);
  EXPECT_TRUE(cost.Evaluate(parameters.data(), r.data(), jacobians.data()));
  const Block& b = blocks[k];
  if (b.kind == Block::Kind::kEuclidean) return ambient[k];
  std::unique_ptr<ceres::Manifold> manifold(b.kind == Block::Kind::kPose3 ? NewPose3Manifold()
                                                                          : NewPose2Manifold());
  RowMatrix plus(manifold->AmbientSize(), manifold->TangentSize());
  EXPECT_TRUE(manifold->PlusJacobian(b.values.data(), plus.data()));
  return ambient[k] * plus;
}

// Central difference of the residual along block k's tangent (Block::Plus).
inline RowMatrix NumericTangentJacobian(const ceres::CostFunction& cost,
                                        const std::vector<Block>& blocks, int k, double h = 1e-6) {
  const int n = blocks[k].TangentSize();
  RowMatrix J(cost.num_residuals(), n);
  for (int c = 0; c < n; ++c) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d[c] = h;
    std::vector<Block> plus = blocks, minus = blocks;
    plus[k] = blocks[k].Plus(d);
    minus[k] = blocks[k].Plus(-d);
    J.col(c) = (Residual(cost, plus) - Residual(cost, minus)) / (2.0 * h);
  }
  return J;
}

// Both Jacobians of every block agree to `tol` relative to the Jacobian's size.
inline void ExpectJacobiansMatchNumeric(const ceres::CostFunction& cost,
                                        const std::vector<Block>& blocks, double tol = 1e-6) {
  for (int k = 0; k < static_cast<int>(blocks.size()); ++k) {
    const RowMatrix analytic = CeresTangentJacobian(cost, blocks, k);
    const RowMatrix numeric = NumericTangentJacobian(cost, blocks, k);
    const double scale = 1.0 + numeric.cwiseAbs().maxCoeff();
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), tol * scale)
        << "block " << k << "\nceres:\n"
        << analytic << "\nnumeric:\n"
        << numeric;
  }
}

}  // namespace camnet::testing
