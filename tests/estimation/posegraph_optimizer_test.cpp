// Specification of the pose-graph optimizer on synthetic graphs with known truth:
//   - noise-free graphs are recovered exactly from a scrambled start (every initialization);
//   - with noise, the minimum's χ² follows its chi-square distribution (which fails if the
//     whitening or the error definitions are off), the estimate beats dead reckoning, and all
//     initializations, backends and orderings reach the same minimum;
//   - the gauge (FIX vertices or the anchor) is held; bad options are refused.

#include "camnet/estimation/smoother/pose_graph_optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

#include "camnet/estimation/smoother/pose_graph_objective.h"
#include "posegraph_test_util.h"

namespace camnet {
namespace {

using testing::MakeSynthetic2d;
using testing::MakeSynthetic3d;
using testing::MaxHeadingError;
using testing::MaxPositionError;
using testing::MaxRotationError;
using testing::RmsPositionError;

Mat3 OdometryCovariance2d() {
  Mat3 c;
  c << 4e-4, 1.5e-4, 3e-5,  //
      1.5e-4, 2e-4, -2e-5,  //
      3e-5, -2e-5, 3e-4;
  return c;
}

Mat6 OdometryCovariance3d() {
  Mat6 c = Mat6::Identity() * 2e-4;
  c(0, 1) = c(1, 0) = 8e-5;
  c(2, 4) = c(4, 2) = -5e-5;
  c(3, 5) = c(5, 3) = 4e-5;
  return c;
}

// 2·½χ² at the minimum of a correctly weighted least-squares problem is χ²-distributed with
// (residuals − free parameters) degrees of freedom: mean d, standard deviation √(2d).
void ExpectChi2Consistent(double half_chi2, int dof) {
  const double chi2 = 2.0 * half_chi2;
  std::cout << "chi2 at the minimum " << chi2 << ", dof " << dof << "\n";
  EXPECT_NEAR(chi2, dof, 4.0 * std::sqrt(2.0 * dof)) << "dof " << dof;
}

TEST(PoseGraphOptimizerTest, RecoversANoiseFreeSe2GraphFromAnyInitialization) {
  std::mt19937_64 rng(201);
  const auto s = MakeSynthetic2d(120, OdometryCovariance2d(), rng);
  for (const auto init : {PoseGraphInitialization::kChordal, PoseGraphInitialization::kOdometry,
                          PoseGraphInitialization::kFile}) {
    SCOPED_TRACE(ToString(init));
    PoseGraph2d graph = s.truth;
    // For kFile: a start 0.3 m / 0.2 rad off everywhere but the anchor.
    std::normal_distribution<double> n(0.0, 1.0);
    for (auto& [id, p] : graph.poses) {
      if (id != 0)
        p = Pose2{p.x + 0.3 * n(rng), p.y + 0.3 * n(rng), WrapAngle(p.theta + 0.2 * n(rng))};
    }
    PoseGraphOptions options;
    options.initialization = init;
    const PoseGraphSummary summary = OptimizePoseGraph(options, &graph);
    EXPECT_TRUE(summary.converged) << summary.termination;
    EXPECT_LT(summary.final_half_chi2, 1e-16);
    EXPECT_LT(MaxPositionError(graph, s.truth), 1e-8);
    EXPECT_LT(MaxHeadingError(graph, s.truth), 1e-9);
  }
}

TEST(PoseGraphOptimizerTest, RecoversANoiseFreeSe3GraphFromAnyInitialization) {
  std::mt19937_64 rng(202);
  const auto s = MakeSynthetic3d(100, OdometryCovariance3d(), rng);
  for (const auto init : {PoseGraphInitialization::kChordal, PoseGraphInitialization::kOdometry,
                          PoseGraphInitialization::kFile}) {
    SCOPED_TRACE(ToString(init));
    PoseGraph3d graph = s.truth;
    std::mt19937_64 noise_rng(7);
    for (auto& [id, T] : graph.poses) {
      if (id != 0) T = BoxPlus(T, 0.1 * testing::Gaussian<6>(Mat6::Identity(), noise_rng));
    }
    PoseGraphOptions options;
    options.initialization = init;
    const PoseGraphSummary summary = OptimizePoseGraph(options, &graph);
    EXPECT_TRUE(summary.converged) << summary.termination;
    EXPECT_LT(summary.final_half_chi2, 1e-16);
    EXPECT_LT(MaxPositionError(graph, s.truth), 1e-8);
    EXPECT_LT(MaxRotationError(graph, s.truth), 1e-9);
  }
}

TEST(PoseGraphOptimizerTest, NoisySe2GraphHasAConsistentChi2AndBeatsDeadReckoning) {
  std::mt19937_64 rng(203);
  const auto s = MakeSynthetic2d(300, OdometryCovariance2d(), rng);
  PoseGraph2d graph = s.noisy;
  const PoseGraphSummary summary = OptimizePoseGraph(PoseGraphOptions{}, &graph);
  EXPECT_TRUE(summary.converged) << summary.termination;
  const int dof = 3 * summary.num_edges - 3 * (summary.num_vertices - 1);
  ExpectChi2Consistent(summary.final_half_chi2, dof);
  const double dead_reckoning = RmsPositionError(s.noisy, s.truth);
  const double optimized = RmsPositionError(graph, s.truth);
  EXPECT_LT(optimized, 0.5 * dead_reckoning) << dead_reckoning;

  // Same minimum from every start, backend and ordering.
  for (const auto init : {PoseGraphInitialization::kOdometry, PoseGraphInitialization::kFile}) {
    for (const auto backend : {SparseBackend::kSuiteSparse, SparseBackend::kEigenSparse}) {
      for (const auto ordering : {SparseOrdering::kBlockAmd, SparseOrdering::kNatural}) {
        PoseGraphOptions options;
        options.initialization = init;
        options.solver.backend = backend;
        options.solver.ordering = ordering;
        PoseGraph2d other = s.noisy;
        const PoseGraphSummary o = OptimizePoseGraph(options, &other);
        EXPECT_NEAR(o.final_half_chi2, summary.final_half_chi2, 1e-8 * summary.final_half_chi2);
        EXPECT_LT(MaxPositionError(other, graph), 1e-6);
      }
    }
  }
}

TEST(PoseGraphOptimizerTest, NoisySe3GraphHasAConsistentChi2AndBeatsDeadReckoning) {
  std::mt19937_64 rng(204);
  const auto s = MakeSynthetic3d(200, OdometryCovariance3d(), rng);
  PoseGraph3d graph = s.noisy;
  const PoseGraphSummary summary = OptimizePoseGraph(PoseGraphOptions{}, &graph);
  EXPECT_TRUE(summary.converged) << summary.termination;
  const int dof = 6 * summary.num_edges - 6 * (summary.num_vertices - 1);
  ExpectChi2Consistent(summary.final_half_chi2, dof);
  EXPECT_LT(RmsPositionError(graph, s.truth), 0.5 * RmsPositionError(s.noisy, s.truth));

  PoseGraphOptions options;
  options.initialization = PoseGraphInitialization::kOdometry;
  options.solver.ordering = SparseOrdering::kCholmodPostordered;
  PoseGraph3d other = s.noisy;
  const PoseGraphSummary o = OptimizePoseGraph(options, &other);
  EXPECT_NEAR(o.final_half_chi2, summary.final_half_chi2, 1e-8 * summary.final_half_chi2);
  EXPECT_LT(MaxPositionError(other, graph), 1e-6);
}

TEST(PoseGraphOptimizerTest, HoldsTheFixedVertices) {
  std::mt19937_64 rng(205);
  auto s = MakeSynthetic2d(60, OdometryCovariance2d(), rng);
  PoseGraph2d graph = s.noisy;
  graph.fixed = {10, 20};
  const Pose2 p10 = graph.poses.at(10), p20 = graph.poses.at(20);
  PoseGraphOptions options;
  options.initialization = PoseGraphInitialization::kFile;
  const PoseGraphSummary summary = OptimizePoseGraph(options, &graph);
  EXPECT_EQ(summary.num_fixed, 2);
  EXPECT_EQ(graph.poses.at(10).x, p10.x);
  EXPECT_EQ(graph.poses.at(20).theta, p20.theta);
  EXPECT_LT(summary.final_half_chi2, summary.initial_half_chi2);
}

TEST(PoseGraphOptimizerTest, RefusesBadOptionsAndFileInitializationWithoutVertices) {
  std::mt19937_64 rng(206);
  auto s = MakeSynthetic2d(10, OdometryCovariance2d(), rng);
  PoseGraphOptions options;
  options.max_iterations = 0;
  EXPECT_THROW(OptimizePoseGraph(options, &s.noisy), std::invalid_argument);
  options = PoseGraphOptions{};
  options.function_tolerance = std::nan("");
  EXPECT_THROW(OptimizePoseGraph(options, &s.noisy), std::invalid_argument);
  options = PoseGraphOptions{};
  options.solver.backend = SparseBackend::kEigenSparse;
  options.solver.ordering = SparseOrdering::kCholmodPostordered;
  EXPECT_THROW(OptimizePoseGraph(options, &s.noisy), std::invalid_argument);
  options = PoseGraphOptions{};
  options.initialization = PoseGraphInitialization::kFile;
  s.noisy.has_vertex_estimates = false;
  EXPECT_THROW(OptimizePoseGraph(options, &s.noisy), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
