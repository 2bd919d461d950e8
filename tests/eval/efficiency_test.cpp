// The efficiency statistics (camnet/eval/efficiency.h) on draws from a known bound, and the
// aligned position bound (InformationBound) against a Monte Carlo of the alignment
// ComputeMapMetrics performs.

#include "camnet/eval/efficiency.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <random>

#include "camnet/eval/metrics.h"
#include "camnet/geometry/pose3.h"
#include "camnet/pipeline/information_bound.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

Eigen::VectorXd Draw(const Eigen::MatrixXd& C, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd z(C.rows());
  for (int i = 0; i < z.size(); ++i) z[i] = g(rng);
  return Eigen::LLT<Eigen::MatrixXd>(C).matrixL() * z;
}

Eigen::MatrixXd RandomSpd(int n, double scale, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = g(rng);
  return scale * scale * (A * A.transpose() / n + 0.2 * Eigen::MatrixXd::Identity(n, n));
}

// Estimates drawn from N(truth, k B): efficiency 1 / k, whitened errors k per dof.
TEST(Efficiency, DrawsFromTheBoundAreEfficientAndInflatedDrawsAreNot) {
  std::mt19937_64 rng(31);
  GroundTruth truth;
  CramerRaoBound bound;
  for (int cam = 0; cam < 3; ++cam) {
    CameraTruth t;
    t.cam = cam;
    t.T_world_cam.translation() = Vec3(cam, 2.0 * cam, 2.0);
    t.camera.params << 790, 785, 320, 240, -0.05, 0.02, 0.0, 0.0, 0.0;
    truth.cameras.push_back(t);
    CameraBound b;
    b.cam = cam;
    b.pose = RandomSpd(6, 0.01, rng);
    b.intrinsics.topLeftCorner<8, 8>() = RandomSpd(8, 0.5, rng);
    for (int k = 0; k < 8; ++k) b.intrinsics_estimated[k] = true;
    bound.cameras.push_back(b);
  }
  for (double inflation : {1.0, 2.0}) {
    std::vector<std::vector<CameraBoundComparison>> runs;
    for (int run = 0; run < 300; ++run) {
      MapEstimate map;
      for (const CameraTruth& t : truth.cameras) {
        const CameraBound& b = bound.cameras[t.cam];
        CameraPoseEstimate e;
        e.cam = t.cam;
        const Eigen::VectorXd xi = Draw(inflation * b.pose, rng);
        e.T_world_cam = BoxPlus(t.T_world_cam, Vec6(xi));
        CameraCalibrationFile k;
        k.camera = t.camera;
        k.camera.params.head<8>() +=
            Draw(inflation * Eigen::MatrixXd(b.intrinsics.topLeftCorner<8, 8>()), rng);
        e.intrinsics = k;
        map.cameras.push_back(e);
      }
      runs.push_back(CompareWithBound(truth, map, bound, std::nullopt));
    }
    const EfficiencyReport report = SummarizeEfficiency(runs);
    ASSERT_EQ(report.cameras.size(), 3u);
    const EfficiencyRow& pooled = report.pooled;
    EXPECT_EQ(pooled.position.samples, 900);
    EXPECT_EQ(pooled.position.runs, 300);
    for (const Efficiency* e :
         {&pooled.position, &pooled.orientation, &pooled.focal, &pooled.principal}) {
      EXPECT_NEAR(e->efficiency, 1.0 / inflation, 0.1 / inflation);
      EXPECT_LT(e->lower, 1.0 / inflation);
      EXPECT_GT(e->upper, 1.0 / inflation);
    }
    EXPECT_NEAR(pooled.pose_whitened_per_dof, inflation, 0.06 * inflation);
    EXPECT_NEAR(pooled.intrinsics_whitened_per_dof, inflation, 0.06 * inflation);
    EXPECT_FALSE(std::isfinite(pooled.position_aligned.efficiency));  // no alignment given
    if (inflation > 1.0) {
      EXPECT_LT(pooled.position.upper, 1.0);
    }
  }
}

// The aligned camera position bound is the covariance of what ComputeMapMetrics' SE(2)
// alignment leaves of an error drawn from the full bound (small draws: first order).
TEST(Efficiency, AlignedPositionBoundIsTheCovarianceAfterTheAlignment) {
  using namespace smoother_testing;
  SceneOptions scene_options;
  scene_options.laps = 1;
  scene_options.step_m = 0.25;
  scene_options.num_cameras = 3;
  scene_options.seed = 3;
  const Scene scene = MakeScene(scene_options);
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFree;
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother);
  GroundTruth truth;
  truth.robot.push_back({scene.t0_ns, scene.start});
  for (const SceneStep& step : scene.steps) truth.robot.push_back({step.t_ns, step.truth});
  std::map<int, Pose3> cameras;
  std::map<int, CameraModel> models;
  for (const SceneCamera& c : scene.cameras) {
    truth.cameras.push_back(CameraTruth{c.cam, c.T_world_cam, c.truth});
    cameras[c.cam] = c.T_world_cam;
    models[c.cam] = c.truth;
  }
  smoother.SetInitialEstimate(truth.robot, cameras, models);
  std::vector<std::int64_t> times;
  for (const StampedPose2& p : truth.robot) times.push_back(p.t_ns);
  const CramerRaoBound bound = InformationBound(smoother, times);
  const SmootherInformation info = smoother.Information();
  const Eigen::MatrixXd Sigma = Eigen::MatrixXd(info.information).inverse();
  ASSERT_EQ(info.step_nodes.size(), truth.robot.size());

  constexpr double kScale = 1e-4;  // first order
  constexpr int kDraws = 3000;
  std::mt19937_64 rng(5);
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(Sigma).matrixL();
  std::normal_distribution<double> g(0.0, 1.0);
  std::map<int, Mat3> aligned, world;
  for (const auto& c : info.cameras) aligned[c.cam] = world[c.cam] = Mat3::Zero();
  for (int draw = 0; draw < kDraws; ++draw) {
    Eigen::VectorXd z(Sigma.rows());
    for (int i = 0; i < z.size(); ++i) z[i] = g(rng);
    const Eigen::VectorXd dx = kScale * (L * z);
    MapEstimate map;
    for (std::size_t i = 0; i < truth.robot.size(); ++i) {
      Pose2 p = truth.robot[i].pose;
      const int block = info.ChainBlockOfNode(info.step_nodes[i]);
      if (block >= 0)
        p = Pose2{p.x + dx[3 * block], p.y + dx[3 * block + 1], p.theta + dx[3 * block + 2]};
      map.trajectory.push_back({truth.robot[i].t_ns, p});
    }
    map.final_robot.t_ns = map.trajectory.back().t_ns;
    map.final_robot.pose = map.trajectory.back().pose;
    for (const auto& c : info.cameras) {
      CameraPoseEstimate e;
      e.cam = c.cam;
      e.T_world_cam = BoxPlus(cameras.at(c.cam), Vec6(dx.segment<6>(c.pose_column)));
      map.cameras.push_back(e);
    }
    const MapMetrics m = ComputeMapMetrics(truth, map);
    ASSERT_TRUE(m.robot.alignment);
    for (const CameraPoseEstimate& e : map.cameras) {
      const Vec3 t_true = cameras.at(e.cam).translation();
      const Vec3 ea = (Lift(*m.robot.alignment) * e.T_world_cam.translation() - t_true) / kScale;
      const Vec3 ew = (e.T_world_cam.translation() - t_true) / kScale;
      aligned[e.cam] += ea * ea.transpose() / kDraws;
      world[e.cam] += ew * ew.transpose() / kDraws;
    }
  }
  for (const CameraBound& b : bound.cameras) {
    ASSERT_TRUE(b.has_position_aligned);
    const double ratio = aligned[b.cam].trace() / b.position_aligned.trace();
    const double world_ratio = world[b.cam].trace() / b.pose.topLeftCorner<3, 3>().trace();
    std::cout << "cam " << b.cam << ": aligned bound " << std::sqrt(b.position_aligned.trace())
              << " m (Monte Carlo / bound " << ratio << "), world "
              << std::sqrt(b.pose.topLeftCorner<3, 3>().trace()) << " m (" << world_ratio << ")\n";
    EXPECT_NEAR(ratio, 1.0, 0.1);
    EXPECT_NEAR(world_ratio, 1.0, 0.1);
  }
}

}  // namespace
}  // namespace camnet
