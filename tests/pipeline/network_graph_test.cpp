// The camera-network graph export (camnet/pipeline/network_graph.h): the information written
// for g2o's error reproduces camnet's Mahalanobis distance (checked with the pose-graph
// objective's own evaluation of g2o's error), and a run's graph has the documented vertices
// and edges and survives a write / read round trip.

#include "camnet/pipeline/network_graph.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "camnet/estimation/smoother/pose_graph_objective.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/target/target_config.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

Mat6 RandomCovariance(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Mat6 A;
  for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = n(rng);
  Vec6 scale;
  scale << 0.01, 0.02, 0.005, 0.003, 0.004, 0.01;  // m and rad
  const Mat6 C = scale.asDiagonal() * (A * A.transpose() + Mat6::Identity()) * scale.asDiagonal();
  return 0.5 * (C + C.transpose());
}

TEST(G2oInformationFromBoxPlus, G2oChi2EqualsTheBoxPlusMahalanobisDistance) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Pose3 measured = Pose3::Identity();
    measured.linear() = ExpSO3(Vec3(n(rng), n(rng), n(rng)));
    measured.translation() = Vec3(n(rng), n(rng), n(rng));
    const Mat6 C = RandomCovariance(rng);
    Vec6 xi;
    for (int i = 0; i < 6; ++i) xi[i] = 1e-4 * n(rng);
    PoseGraph3d graph;
    graph.poses[0] = Pose3::Identity();
    graph.poses[1] = BoxPlus(measured, xi);
    PoseGraph3dEdge edge;
    edge.from = 0;
    edge.to = 1;
    edge.T_from_to = measured;
    edge.information = G2oInformationFromBoxPlus(measured, C);
    graph.edges.push_back(edge);
    const double expected = 0.5 * xi.dot(C.ldlt().solve(xi));
    EXPECT_NEAR(HalfChi2(graph, G2oInformationConvention::kG2o), expected, 1e-3 * expected)
        << "trial " << trial;
  }
}

TEST(G2oInformationFromBoxPlus, RefusesASingularCovariance) {
  Mat6 C = Mat6::Identity();
  C(3, 3) = 0.0;
  EXPECT_THROW(G2oInformationFromBoxPlus(Pose3::Identity(), C), std::invalid_argument);
}

TEST(CameraNetworkGraph, HoldsTheRunAndRoundTripsThroughG2o) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun prepared = pipeline.Prepare(dataset, {}, target);
  std::unique_ptr<Estimator> ekf = MakeEstimator(Backend::kEkf, dataset, BackendOptions{});
  const MappingRun run = pipeline.Filter(dataset, prepared, *ekf, "ekf");
  const MapEstimate& estimate = run.results.estimate;
  const PoseGraph3d graph = CameraNetworkGraph(
      estimate, dataset.odometry, OdometryModel(dataset.odometry_noise), prepared.measurements);
  const int n = static_cast<int>(dataset.odometry.size());
  ASSERT_EQ(graph.poses.size(), static_cast<std::size_t>(n) + estimate.cameras.size());
  EXPECT_EQ(graph.edges.size(), static_cast<std::size_t>(n - 1) + prepared.measurements.size());
  EXPECT_EQ(graph.fixed, std::set<int>{0});
  for (std::size_t i = 0; i < estimate.cameras.size(); ++i) {
    EXPECT_TRUE(
        graph.poses.at(n + static_cast<int>(i)).isApprox(estimate.cameras[i].T_world_cam, 1e-12));
  }
  // Camera edges go from the camera's vertex to the robot pose at the measurement's time.
  const PoseGraph3dEdge& first_camera_edge = graph.edges[n - 1];
  EXPECT_GE(first_camera_edge.from, n);
  EXPECT_EQ(dataset.odometry[first_camera_edge.to].t_ns, prepared.measurements.front().t_ns);

  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "camnet_network_graph.g2o";
  WriteG2o(graph, path);
  const PoseGraph3d back = std::get<PoseGraph3d>(ReadG2o(path));
  ASSERT_EQ(back.poses.size(), graph.poses.size());
  ASSERT_EQ(back.edges.size(), graph.edges.size());
  EXPECT_EQ(back.fixed, graph.fixed);
  EXPECT_NEAR(HalfChi2(back, G2oInformationConvention::kG2o),
              HalfChi2(graph, G2oInformationConvention::kG2o),
              1e-9 * HalfChi2(graph, G2oInformationConvention::kG2o));
  std::filesystem::remove(path);

  // A trajectory that does not match the odometry is refused.
  MapEstimate short_estimate = estimate;
  short_estimate.trajectory.pop_back();
  EXPECT_THROW(CameraNetworkGraph(short_estimate, dataset.odometry,
                                  OdometryModel(dataset.odometry_noise), prepared.measurements),
               std::invalid_argument);
}

}  // namespace
}  // namespace camnet
