// Acceptance on the public pose-graph benchmarks (data/posegraph/, skipped when absent):
//   - parking-garage (SE(3)): SE-Sync's objective of our optimum within 1 % of the published
//     global optimum 1.263;
//   - intel (SE(2)): ½χ² <= 22.27 (the χ² of the point Ceres' pose_graph_2d example reaches),
//     with SE-Sync's objective reported next to its published 52.35 (SE-Sync weights rotation
//     twice as much as χ² in 2-D, so the two optima differ);
//   - tinyGrid3D / smallGrid3D: smoke tests, every initialization reaching the same minimum.

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "camnet/estimation/smoother/pose_graph_optimizer.h"
#include "camnet/io/g2o.h"
#include "test_support.h"

namespace camnet {
namespace {

template <typename Graph>
Graph Read(const std::filesystem::path& path) {
  return std::get<Graph>(ReadG2o(path));
}

void Report(const char* name, const PoseGraphSummary& s) {
  std::cout << name << ": 1/2 chi2 " << s.initial_half_chi2 << " -> " << s.final_half_chi2
            << ", SE-Sync f " << s.initial_sesync << " -> " << s.final_sesync << ", "
            << s.iterations << " iterations, " << s.solve_seconds << " s\n";
  ::testing::Test::RecordProperty("final_half_chi2", std::to_string(s.final_half_chi2));
  ::testing::Test::RecordProperty("final_sesync", std::to_string(s.final_sesync));
}

TEST(PoseGraphBenchmarkTest, ParkingGarageReachesTheSeSyncOptimum) {
  CAMNET_REQUIRE_SHARED_DATA("posegraph");
  auto graph = Read<PoseGraph3d>(shared_data_dir / "posegraph" / "parking-garage.g2o");
  const PoseGraphSummary s = OptimizePoseGraph(PoseGraphOptions{}, &graph);
  Report("parking-garage", s);
  EXPECT_TRUE(s.converged) << s.termination;
  constexpr double kPublishedOptimum = 1.263;
  EXPECT_NEAR(s.final_sesync, kPublishedOptimum, 0.01 * kPublishedOptimum);
}

TEST(PoseGraphBenchmarkTest, IntelReachesTheCeresExampleChi2) {
  CAMNET_REQUIRE_SHARED_DATA("posegraph");
  auto graph = Read<PoseGraph2d>(shared_data_dir / "posegraph" / "intel.g2o");
  // From the file's own initial guess, as Ceres' example starts.
  PoseGraphOptions options;
  options.initialization = PoseGraphInitialization::kFile;
  const PoseGraphSummary s = OptimizePoseGraph(options, &graph);
  Report("intel", s);
  std::cout << "intel: SE-Sync objective " << s.final_sesync << " (published optimum 52.35)\n";
  EXPECT_TRUE(s.converged) << s.termination;
  EXPECT_LE(s.final_half_chi2, 22.27);
  // The χ² minimizer is not SE-Sync's minimizer, but it must be close in SE-Sync's terms.
  EXPECT_GE(s.final_sesync, 52.35 * 0.999);
  EXPECT_LT(s.final_sesync, 52.35 * 1.05);
}

TEST(PoseGraphBenchmarkTest, GridSmokeTestsReachOneMinimumFromEveryStart) {
  CAMNET_REQUIRE_SHARED_DATA("posegraph");
  for (const char* name : {"tinyGrid3D.g2o", "smallGrid3D.g2o"}) {
    SCOPED_TRACE(name);
    const auto file = Read<PoseGraph3d>(shared_data_dir / "posegraph" / name);
    double reference = -1.0;
    for (const auto init : {PoseGraphInitialization::kChordal, PoseGraphInitialization::kOdometry,
                            PoseGraphInitialization::kFile}) {
      PoseGraph3d graph = file;
      PoseGraphOptions options;
      options.initialization = init;
      const PoseGraphSummary s = OptimizePoseGraph(options, &graph);
      EXPECT_TRUE(s.converged) << s.termination;
      EXPECT_LT(s.final_half_chi2, s.file_half_chi2);
      if (reference < 0) {
        reference = s.final_half_chi2;
        Report(name, s);
      }
      EXPECT_NEAR(s.final_half_chi2, reference, 1e-6 * reference);
    }
  }
}

}  // namespace
}  // namespace camnet
