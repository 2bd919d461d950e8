// Specification of the pose-graph initializers: on noise-free graphs both chordal relaxation
// and dead reckoning reproduce the truth exactly (relative to the anchor, which stays put);
// dead reckoning follows the odometry chain rather than loop closures; disconnected graphs are
// refused by name.

#include "camnet/estimation/smoother/pose_graph_initialization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "posegraph_test_util.h"

namespace camnet {
namespace {

using testing::MakeSynthetic2d;
using testing::MakeSynthetic3d;
using testing::MaxHeadingError;
using testing::MaxPositionError;
using testing::MaxRotationError;

Mat3 Covariance2d() {
  Mat3 c;
  c << 4e-4, 1e-4, 2e-5,  //
      1e-4, 2e-4, -1e-5,  //
      2e-5, -1e-5, 1e-4;
  return c;
}

Mat6 Covariance3d() {
  Mat6 c = Mat6::Identity() * 1e-4;
  c(0, 1) = c(1, 0) = 3e-5;
  c(2, 4) = c(4, 2) = -2e-5;
  c(3, 5) = c(5, 3) = 1e-5;
  return c;
}

// The initializers start from scrambled poses (every vertex but the anchor at identity).
PoseGraph2d Scrambled2d(PoseGraph2d graph) {
  const int anchor = PoseGraphAnchor(graph);
  for (auto& [id, pose] : graph.poses)
    if (id != anchor) pose = Pose2{};
  return graph;
}

PoseGraph3d Scrambled3d(PoseGraph3d graph) {
  const int anchor = PoseGraphAnchor(graph);
  for (auto& [id, pose] : graph.poses)
    if (id != anchor) pose = Pose3::Identity();
  return graph;
}

TEST(PoseGraphInitializationTest, ChordalIsExactOnANoiseFreeSe2Graph) {
  std::mt19937_64 rng(101);
  const auto s = MakeSynthetic2d(150, Covariance2d(), rng);
  ASSERT_GT(s.truth.edges.size(), 200u);  // loop closures exist
  PoseGraph2d graph = Scrambled2d(s.truth);
  InitializeChordal(&graph, G2oInformationConvention::kAsGiven);
  EXPECT_LT(MaxPositionError(graph, s.truth), 1e-9);
  EXPECT_LT(MaxHeadingError(graph, s.truth), 1e-10);
}

TEST(PoseGraphInitializationTest, ChordalIsExactOnANoiseFreeSe3GraphWithArbitraryRotations) {
  std::mt19937_64 rng(102);
  const auto s = MakeSynthetic3d(100, Covariance3d(), rng);
  ASSERT_GT(s.truth.edges.size(), 200u);
  for (const auto convention :
       {G2oInformationConvention::kAsGiven, G2oInformationConvention::kG2o}) {
    PoseGraph3d graph = Scrambled3d(s.truth);
    InitializeChordal(&graph, convention);
    EXPECT_LT(MaxPositionError(graph, s.truth), 1e-9);
    EXPECT_LT(MaxRotationError(graph, s.truth), 1e-10);
  }
}

TEST(PoseGraphInitializationTest, OdometryIsExactOnNoiseFreeGraphs) {
  std::mt19937_64 rng(103);
  const auto s2 = MakeSynthetic2d(150, Covariance2d(), rng);
  PoseGraph2d g2 = Scrambled2d(s2.truth);
  InitializeOdometry(&g2);
  EXPECT_LT(MaxPositionError(g2, s2.truth), 1e-9);
  const auto s3 = MakeSynthetic3d(100, Covariance3d(), rng);
  PoseGraph3d g3 = Scrambled3d(s3.truth);
  InitializeOdometry(&g3);
  EXPECT_LT(MaxPositionError(g3, s3.truth), 1e-9);
  EXPECT_LT(MaxRotationError(g3, s3.truth), 1e-9);
}

TEST(PoseGraphInitializationTest, OdometryComposesTheChainNotTheLoopClosures) {
  // 0 -> 1 -> 2 -> 3 by odometry, and a loop closure 0 -> 3 that disagrees by 1 m: dead
  // reckoning must put vertex 3 where the chain says, although the closure is one hop away.
  PoseGraph2d graph;
  for (int k = 0; k < 4; ++k) graph.poses[k] = Pose2{};
  for (int k = 0; k < 3; ++k) {
    PoseGraph2dEdge e;
    e.from = k;
    e.to = k + 1;
    e.T_from_to = Pose2{1.0, 0.0, 0.0};
    graph.edges.push_back(e);
  }
  PoseGraph2dEdge closure;
  closure.from = 0;
  closure.to = 3;
  closure.T_from_to = Pose2{4.0, 0.0, 0.0};
  graph.edges.push_back(closure);
  InitializeOdometry(&graph);
  EXPECT_NEAR(graph.poses.at(3).x, 3.0, 1e-15);
  // Edges are also followed backwards (to -> from), composing the inverse.
  std::swap(graph.edges[1].from, graph.edges[1].to);
  graph.edges[1].T_from_to = Inverse(graph.edges[1].T_from_to);
  InitializeOdometry(&graph);
  EXPECT_NEAR(graph.poses.at(3).x, 3.0, 1e-15);
}

TEST(PoseGraphInitializationTest, TheAnchorIsTheLowestFixedVertexAndStaysPut) {
  std::mt19937_64 rng(104);
  auto s = MakeSynthetic3d(40, Covariance3d(), rng);
  s.truth.fixed = {7, 12};
  EXPECT_EQ(PoseGraphAnchor(s.truth), 7);
  PoseGraph3d graph = Scrambled3d(s.truth);
  EXPECT_TRUE(graph.poses.at(7).isApprox(s.truth.poses.at(7)));
  InitializeChordal(&graph, G2oInformationConvention::kAsGiven);
  EXPECT_EQ(graph.poses.at(7).matrix(), s.truth.poses.at(7).matrix());
  EXPECT_LT(MaxPositionError(graph, s.truth), 1e-9);
  s.truth.fixed.clear();
  EXPECT_EQ(PoseGraphAnchor(s.truth), 0);
}

TEST(PoseGraphInitializationTest, RefusesDisconnectedAndEmptyGraphs) {
  PoseGraph2d graph;
  EXPECT_THROW(InitializeChordal(&graph, G2oInformationConvention::kAsGiven),
               std::invalid_argument);
  for (int k = 0; k < 4; ++k) graph.poses[k] = Pose2{};
  PoseGraph2dEdge e;
  e.from = 0;
  e.to = 1;
  graph.edges.push_back(e);
  e.from = 2;
  e.to = 3;
  graph.edges.push_back(e);
  try {
    InitializeOdometry(&graph);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(),
                ::testing::HasSubstr("vertex 2 cannot be reached from anchor vertex 0"));
  }
  EXPECT_THROW(InitializeChordal(&graph, G2oInformationConvention::kAsGiven),
               std::invalid_argument);
}

}  // namespace
}  // namespace camnet
