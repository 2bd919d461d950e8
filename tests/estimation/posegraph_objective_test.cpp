// Specification of the pose-graph objectives: SE-Sync's f against a hand evaluation of its
// definition, the g2o information conventions against g2o's own error, and ½χ² against the
// cost Ceres computes from the factors (which checks the whitening with non-diagonal Λ).

#include "camnet/estimation/smoother/pose_graph_objective.h"

#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/estimation/smoother/pose2_between_factor.h"
#include "camnet/estimation/smoother/pose3_between_factor.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "posegraph_test_util.h"

namespace camnet {
namespace {

PoseGraph2d TwoVertexGraph2d() {
  PoseGraph2d g;
  g.poses[0] = Pose2{0.5, -1.0, 0.3};
  g.poses[1] = Pose2{1.5, 0.2, 0.45};
  PoseGraph2dEdge e;
  e.from = 0;
  e.to = 1;
  e.T_from_to = Pose2{1.3, 0.8, 0.1};
  e.information << 40, 5, 1,  //
      5, 10, 2,               //
      1, 2, 30;
  g.edges.push_back(e);
  return g;
}

TEST(SeSyncObjectiveTest, Se2MatchesTheDefinition) {
  // f = κ ‖R_j − R_i R̃‖²_F + τ ‖t_j − t_i − R_i t̃‖², κ = I₃₃, τ = 2 / tr(I_tt⁻¹).
  const PoseGraph2d g = TwoVertexGraph2d();
  const double ci = std::cos(0.3), si = std::sin(0.3);
  // ‖R(a) − R(b)‖²_F = 4 (1 − cos(a − b)).
  const double rotation = 4.0 * (1.0 - std::cos(0.45 - 0.3 - 0.1));
  const double dx = 1.5 - 0.5 - (ci * 1.3 - si * 0.8);
  const double dy = 0.2 + 1.0 - (si * 1.3 + ci * 0.8);
  // I_tt = [40 5; 5 10]: inverse trace = (10 + 40) / (400 − 25).
  const double tau = 2.0 / (50.0 / 375.0);
  EXPECT_NEAR(SeSyncObjective(g), 30.0 * rotation + tau * (dx * dx + dy * dy), 1e-12);
}

TEST(SeSyncObjectiveTest, Se3MatchesTheDefinition) {
  PoseGraph3d g;
  Pose3 a = Pose3::Identity(), b = Pose3::Identity(), z = Pose3::Identity();
  a.linear() = Eigen::AngleAxisd(0.4, Vec3::UnitX()).toRotationMatrix();
  a.translation() = Vec3(1, 2, 3);
  b.linear() = Eigen::AngleAxisd(0.7, Vec3::UnitX()).toRotationMatrix();
  b.translation() = Vec3(1.5, 2, 3);
  z.linear() = Eigen::AngleAxisd(0.2, Vec3::UnitX()).toRotationMatrix();
  z.translation() = Vec3(0.4, 0.1, 0);
  g.poses[0] = a;
  g.poses[1] = b;
  PoseGraph3dEdge e;
  e.from = 0;
  e.to = 1;
  e.T_from_to = z;
  e.information = Mat6::Zero();
  e.information.topLeftCorner<3, 3>() = Vec3(1, 2, 4).asDiagonal();
  e.information.bottomRightCorner<3, 3>() = Vec3(10, 20, 40).asDiagonal();
  g.edges.push_back(e);
  // Rotations about one axis: ‖R_j − R_i R̃‖²_F = 4 (1 − cos(0.7 − 0.4 − 0.2)).
  const double kappa = 3.0 / (2.0 * (0.1 + 0.05 + 0.025));
  const double tau = 3.0 / (1.0 + 0.5 + 0.25);
  const Vec3 dt = Vec3(0.5, 0, 0) - a.linear() * Vec3(0.4, 0.1, 0);
  EXPECT_NEAR(SeSyncObjective(g), kappa * 4.0 * (1.0 - std::cos(0.1)) + tau * dt.squaredNorm(),
              1e-12);
}

TEST(FactorInformationTest, G2oConventionReproducesG2osSe2Chi2Exactly) {
  // g2o's EDGE_SE2 error: (x, y, θ) of z⁻¹ ∘ (a⁻¹ ∘ b), weighted by the file's information.
  const PoseGraph2d g = TwoVertexGraph2d();
  const PoseGraph2dEdge& e = g.edges[0];
  const Pose2 err = Compose(Inverse(e.T_from_to), Between(g.poses.at(0), g.poses.at(1)));
  const Vec3 v(err.x, err.y, err.theta);
  EXPECT_NEAR(HalfChi2(g, G2oInformationConvention::kG2o), 0.5 * v.dot(e.information * v), 1e-12);
  EXPECT_EQ(FactorInformation(e, G2oInformationConvention::kAsGiven), e.information);
}

TEST(FactorInformationTest, G2oConventionReproducesG2osSe3Chi2ToFirstOrder) {
  // g2o's EDGE_SE3:QUAT error: (t, vec(q)) of z⁻¹ T_i⁻¹ T_j with w >= 0.
  std::mt19937_64 rng(111);
  const Mat6 covariance = Mat6::Identity() * 1e-4 + Mat6::Constant(2e-5);
  const auto s = testing::MakeSynthetic3d(30, covariance, rng);
  PoseGraph3d g = s.noisy;
  g.poses = s.truth.poses;  // errors of the size of the noise (~1e-2)
  double g2o_chi2 = 0.0;
  for (const PoseGraph3dEdge& e : g.edges) {
    const Pose3 err = Compose(Inverse(e.T_from_to), Between(g.poses.at(e.from), g.poses.at(e.to)));
    Eigen::Quaterniond q(err.linear());
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    Vec6 v;
    v << err.translation(), q.vec();
    g2o_chi2 += v.dot(e.information * v);
  }
  const double ours = 2.0 * HalfChi2(g, G2oInformationConvention::kG2o);
  EXPECT_NEAR(ours, g2o_chi2, 1e-3 * g2o_chi2);
  // Read as given, the rotation part weighs ~4x more.
  EXPECT_GT(2.0 * HalfChi2(g, G2oInformationConvention::kAsGiven), 1.5 * g2o_chi2);
}

TEST(HalfChi2Test, EqualsTheCeresCostOfTheFactorsWithNonDiagonalInformation) {
  std::mt19937_64 rng(112);
  Mat3 c2;
  c2 << 4e-3, 1e-3, 3e-4,  //
      1e-3, 2e-3, -2e-4,   //
      3e-4, -2e-4, 1e-3;
  const auto s2 = testing::MakeSynthetic2d(60, c2, rng);
  Mat6 c3 = Mat6::Identity() * 1e-3;
  c3(0, 4) = c3(4, 0) = 3e-4;
  c3(1, 2) = c3(2, 1) = -2e-4;
  const auto s3 = testing::MakeSynthetic3d(60, c3, rng);
  for (const auto convention :
       {G2oInformationConvention::kAsGiven, G2oInformationConvention::kG2o}) {
    {
      std::map<int, Pose2Block> blocks;
      for (const auto& [id, p] : s2.noisy.poses) blocks[id] = ToBlock(p);
      ceres::Problem problem;
      for (const PoseGraph2dEdge& e : s2.noisy.edges) {
        problem.AddResidualBlock(
            Pose2BetweenFactor::Create(
                e.T_from_to, SqrtInformationFromInformation<3>(FactorInformation(e, convention))),
            nullptr, blocks[e.from].data(), blocks[e.to].data());
      }
      double cost = 0.0;
      problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
      const double expected = HalfChi2(s2.noisy, convention);
      EXPECT_GT(expected, 1.0);
      EXPECT_NEAR(cost, expected, 1e-9 * expected);
    }
    {
      std::map<int, Pose3Block> blocks;
      for (const auto& [id, T] : s3.noisy.poses) blocks[id] = ToBlock(T);
      ceres::Problem problem;
      for (const PoseGraph3dEdge& e : s3.noisy.edges) {
        problem.AddResidualBlock(
            Pose3BetweenFactor::Create(
                e.T_from_to, SqrtInformationFromInformation<6>(FactorInformation(e, convention))),
            nullptr, blocks[e.from].data(), blocks[e.to].data());
      }
      double cost = 0.0;
      problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
      const double expected = HalfChi2(s3.noisy, convention);
      EXPECT_GT(expected, 1.0);
      EXPECT_NEAR(cost, expected, 1e-9 * expected);
    }
  }
}

}  // namespace
}  // namespace camnet
