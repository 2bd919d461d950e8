// The smoother's marginal covariances (ceres::Covariance, SPARSE_QR) against the inverse of the
// dense Gauss-Newton Hessian JᵀJ of an independently assembled problem: the same factors at
// the smoother's answer, Jacobian from ceres::Problem::Evaluate, inverted densely.

#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "camnet/estimation/smoother/corner_reprojection_factor.h"
#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/estimation/smoother/pose2_between_factor.h"
#include "camnet/estimation/smoother/pose2_prior_factor.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "estimation/network_smoother_test_scene.h"

namespace camnet {
namespace {

using smoother_testing::FeedScene;
using smoother_testing::MakeScene;
using smoother_testing::MeasurementOf;
using smoother_testing::Scene;
using smoother_testing::SceneOptions;

// r = L⁻¹ (k_S − k̄_S) with L Lᵀ = Σ_SS over the free entries S: whitening by the inverse
// lower Cholesky factor of the covariance, written independently of the smoother's U.
struct IntrinsicsPrior {
  IntrinsicsVector mean;
  Eigen::MatrixXd L_inv;  // |S| x |S|
  std::vector<int> free;
  template <typename T>
  bool operator()(const T* k, T* r) const {
    const int n = static_cast<int>(free.size());
    for (int a = 0; a < n; ++a) {
      r[a] = T(0);
      for (int b = 0; b < n; ++b) r[a] += L_inv(a, b) * (k[free[b]] - T(mean[free[b]]));
    }
    for (int a = n; a < kNumIntrinsics; ++a) r[a] = T(0);
    return true;
  }
};

class CovarianceVsDenseHessian : public ::testing::TestWithParam<SmootherIntrinsics> {};

TEST_P(CovarianceVsDenseHessian, MarginalsAreBlocksOfTheInverseHessian) {
  SceneOptions scene_options;
  scene_options.laps = 1;
  scene_options.step_m = 0.25;
  scene_options.num_cameras = 3;
  scene_options.seed = 5;
  const Scene scene = MakeScene(scene_options);
  // A proper prior on the first pose keeps every block variable (nothing held constant), so
  // the dense Hessian is the full one.
  const Mat3 prior = Eigen::Vector3d(1e-4, 4e-4, 1e-4).asDiagonal();
  SmootherOptions options;
  options.intrinsics = GetParam();
  options.corner_loss = SmootherLoss::kNone;  // JᵀJ is then exactly what Ceres factors
  NetworkSmoother smoother(scene.start, prior, scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother);
  const SmootherSummary summary = smoother.Solve();
  ASSERT_TRUE(summary.usable) << summary.message;
  ASSERT_TRUE(summary.covariance_ok) << summary.message;

  // --- The independent problem at the smoother's answer. ---
  ceres::Problem problem;
  const std::vector<StampedPose2> trajectory = smoother.Trajectory();
  ASSERT_EQ(trajectory.size(), scene.steps.size() + 1);  // every step moved: one node each
  std::vector<Pose2Block> nodes;
  for (const auto& pose : trajectory) nodes.push_back(ToBlock(pose.pose));
  std::map<int, Pose3Block> cameras;
  std::map<int, IntrinsicsVector> intrinsics;
  for (int cam : smoother.Cameras()) {
    cameras[cam] = ToBlock(smoother.CameraPose(cam));
    intrinsics[cam] = smoother.Intrinsics(cam).params;
  }
  std::vector<double*> blocks;
  for (auto& node : nodes) {
    problem.AddParameterBlock(node.data(), 3, NewPose2Manifold());
    blocks.push_back(node.data());
  }
  for (auto& [cam, block] : cameras) {
    problem.AddParameterBlock(block.data(), 7, NewPose3Manifold());
    blocks.push_back(block.data());
  }
  const bool free = GetParam() != SmootherIntrinsics::kFixed;
  std::vector<int> free_index;
  for (int k = 0; k < kNumIntrinsics; ++k) {
    if (free && options.free_intrinsics[k]) free_index.push_back(k);
  }
  std::vector<int> fixed_index;
  for (int k = 0; k < kNumIntrinsics; ++k) {
    if (std::find(free_index.begin(), free_index.end(), k) == free_index.end()) {
      fixed_index.push_back(k);
    }
  }
  for (auto& [cam, k] : intrinsics) {
    problem.AddParameterBlock(k.data(), kNumIntrinsics);
    if (!free) {
      problem.SetParameterBlockConstant(k.data());
      continue;
    }
    problem.SetManifold(k.data(), new ceres::SubsetManifold(kNumIntrinsics, fixed_index));
    blocks.push_back(k.data());
    if (GetParam() == SmootherIntrinsics::kFreeWithPrior) {
      const auto& camera = scene.cameras[cam];
      Eigen::MatrixXd sub(free_index.size(), free_index.size());
      for (std::size_t a = 0; a < free_index.size(); ++a)
        for (std::size_t b = 0; b < free_index.size(); ++b)
          sub(a, b) = camera.calibration_covariance(free_index[a], free_index[b]);
      const Eigen::MatrixXd L = sub.llt().matrixL();
      auto* functor = new IntrinsicsPrior{camera.calibrated.params, L.inverse(), free_index};
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<IntrinsicsPrior, kNumIntrinsics, kNumIntrinsics>(functor),
          nullptr, k.data());
    }
  }
  problem.AddResidualBlock(
      Pose2PriorFactor::Create(scene.start, SqrtInformationFromCovariance<3>(prior)), nullptr,
      nodes[0].data());
  const Mat3 floor = Eigen::Vector3d(std::pow(options.odometry_min_sigma_m, 2),
                                     std::pow(options.odometry_min_sigma_m, 2),
                                     std::pow(options.odometry_min_sigma_rad, 2))
                         .asDiagonal();
  const Mat2 U_px = Mat2::Identity() / options.pixel_sigma_px;
  for (std::size_t k = 0; k < scene.steps.size(); ++k) {
    const auto& step = scene.steps[k];
    problem.AddResidualBlock(
        Pose2BetweenFactor::Create(
            step.increment, SqrtInformationFromCovariance<3>(step.increment_covariance + floor)),
        nullptr, nodes[k].data(), nodes[k + 1].data());
    for (const auto& image : step.images) {
      if (!MeasurementOf(scene, image)) continue;  // the smoother never saw it either
      for (const auto& tag : image.tags) {
        const auto corners = scene.target.CornersInRobot(tag.tag_id);
        for (int c = 0; c < 4; ++c) {
          problem.AddResidualBlock(
              CornerReprojectionFactor::CreateAutoDiff(corners[c], tag.corners[c], U_px), nullptr,
              cameras[image.cam].data(), nodes[k + 1].data(), intrinsics[image.cam].data());
        }
      }
    }
  }

  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = blocks;
  ceres::CRSMatrix crs;
  ASSERT_TRUE(problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &crs));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) J(r, crs.cols[i]) = crs.values[i];
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::MatrixXd Sigma = H.ldlt().solve(Eigen::MatrixXd::Identity(H.rows(), H.cols()));

  // Column offsets of each block in the tangent-space Jacobian.
  const int n_nodes = static_cast<int>(nodes.size());
  const int camera_offset = 3 * n_nodes;
  const int intrinsics_offset = camera_offset + 6 * static_cast<int>(cameras.size());
  const int m = static_cast<int>(free_index.size());
  auto close = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return (a - b).norm() <= 1e-6 * b.norm();
  };
  const int last = 3 * (n_nodes - 1);
  EXPECT_TRUE(close(smoother.RobotCovariance(), Sigma.block(last, last, 3, 3)))
      << smoother.RobotCovariance() << "\nvs\n"
      << Sigma.block(last, last, 3, 3);
  int c = 0;
  for (const auto& [cam, block] : cameras) {
    const int o = camera_offset + 6 * c;
    EXPECT_TRUE(close(smoother.CameraCovariance(cam), Sigma.block(o, o, 6, 6))) << "camera " << cam;
    const Eigen::Matrix<double, 9, 9> joint = smoother.RobotCameraCovariance(cam);
    EXPECT_TRUE(close(joint.topRightCorner<3, 6>(), Sigma.block(last, o, 3, 6)))
        << "camera " << cam;
    const IntrinsicsCovariance K = smoother.IntrinsicsCovarianceOf(cam);
    if (free) {
      Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(kNumIntrinsics, kNumIntrinsics);
      const int ko = intrinsics_offset + m * c;
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b) expected(free_index[a], free_index[b]) = Sigma(ko + a, ko + b);
      EXPECT_TRUE(close(K, expected)) << "camera " << cam;
    } else {
      EXPECT_TRUE(K.isZero(0.0));
    }
    ++c;
  }
  // Every camera at once, cross terms included, in the order asked for (here the reverse of
  // the id order of `cameras`, which fixes the column offsets).
  std::vector<int> reversed;
  for (auto it = cameras.rbegin(); it != cameras.rend(); ++it) reversed.push_back(it->first);
  const Eigen::MatrixXd all = smoother.CamerasCovariance(reversed);
  const int n_cams = static_cast<int>(reversed.size());
  ASSERT_EQ(all.rows(), 6 * n_cams);
  for (int a = 0; a < n_cams; ++a) {
    for (int b = 0; b < n_cams; ++b) {
      const int oa = camera_offset + 6 * (n_cams - 1 - a);
      const int ob = camera_offset + 6 * (n_cams - 1 - b);
      EXPECT_TRUE(close(all.block(6 * a, 6 * b, 6, 6), Sigma.block(oa, ob, 6, 6)))
          << "cameras " << reversed[a] << ", " << reversed[b];
    }
  }
  // The cross terms are not negligible here: the cameras share the robot's drift.
  EXPECT_GT(Sigma.block(camera_offset, camera_offset + 6, 6, 6).norm(),
            1e-2 * Sigma.block(camera_offset, camera_offset, 6, 6).norm());
  // The robot (the last pose) with the cameras, one joint matrix, cross terms included.
  const Eigen::MatrixXd robot_cams = smoother.RobotCamerasCovariance(reversed);
  ASSERT_EQ(robot_cams.rows(), 3 + 6 * n_cams);
  EXPECT_TRUE(close(robot_cams.topLeftCorner<3, 3>(), Sigma.block(last, last, 3, 3)));
  for (int a = 0; a < n_cams; ++a) {
    const int oa = camera_offset + 6 * (n_cams - 1 - a);
    EXPECT_TRUE(close(robot_cams.block(0, 3 + 6 * a, 3, 6), Sigma.block(last, oa, 3, 6)))
        << "robot, camera " << reversed[a];
    for (int b = 0; b < n_cams; ++b) {
      const int ob = camera_offset + 6 * (n_cams - 1 - b);
      EXPECT_TRUE(close(robot_cams.block(3 + 6 * a, 3 + 6 * b, 6, 6), Sigma.block(oa, ob, 6, 6)))
          << "cameras " << reversed[a] << ", " << reversed[b];
    }
  }
  EXPECT_THROW(smoother.CamerasCovariance({reversed[0], reversed[0]}), std::invalid_argument);
  EXPECT_THROW(smoother.RobotCamerasCovariance({reversed[0], reversed[0]}), std::invalid_argument);
  EXPECT_THROW(smoother.CamerasCovariance({12345}), std::invalid_argument);
  // A robot pose in the middle of the run, on demand.
  const int middle = n_nodes / 2;
  const Mat3 mid = smoother.RobotCovariances({trajectory[middle].t_ns}).front();
  EXPECT_TRUE(close(mid, Sigma.block(3 * middle, 3 * middle, 3, 3)));
}

INSTANTIATE_TEST_SUITE_P(Intrinsics, CovarianceVsDenseHessian,
                         ::testing::Values(SmootherIntrinsics::kFixed, SmootherIntrinsics::kFree,
                                           SmootherIntrinsics::kFreeWithPrior));

TEST(NetworkSmootherCovarianceTest, SparseCholeskyAgreesWithCeresSparseQr) {
  // The default (one Cholesky factorization with the blocks asked for last) against
  // ceres::Covariance's SuiteSparseQR on the same solved corner problem, intrinsics free and
  // the Huber loss on (both weigh the corners by the loss the same way).
  SceneOptions scene_options;
  scene_options.laps = 2;
  scene_options.num_cameras = 4;
  scene_options.seed = 8;
  const Scene scene = MakeScene(scene_options);
  SmootherOptions cholesky;
  cholesky.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  SmootherOptions qr = cholesky;
  qr.covariance_algorithm = SmootherCovarianceAlgorithm::kSparseQrSuiteSparse;
  NetworkSmoother a(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, cholesky);
  NetworkSmoother b(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, qr);
  FeedScene(scene, a);
  FeedScene(scene, b);
  ASSERT_TRUE(a.Solve().covariance_ok);
  ASSERT_TRUE(b.Solve().covariance_ok);
  auto close = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    return (x - y).norm() <= 1e-6 * y.norm();
  };
  EXPECT_TRUE(close(a.RobotCovariance(), b.RobotCovariance()));
  for (int cam : a.Cameras()) {
    EXPECT_TRUE(close(a.CameraCovariance(cam), b.CameraCovariance(cam))) << "camera " << cam;
    EXPECT_TRUE(close(a.RobotCameraCovariance(cam), b.RobotCameraCovariance(cam)))
        << "camera " << cam;
    EXPECT_TRUE(close(a.IntrinsicsCovarianceOf(cam), b.IntrinsicsCovarianceOf(cam)))
        << "camera " << cam;
  }
  EXPECT_TRUE(close(a.CamerasCovariance(a.Cameras()), b.CamerasCovariance(b.Cameras())));
  EXPECT_TRUE(close(a.RobotCamerasCovariance({2, 0}), b.RobotCamerasCovariance({2, 0})));
  const std::int64_t t = scene.steps[scene.steps.size() / 3].t_ns;
  EXPECT_TRUE(close(a.RobotCovariances({t}).front(), b.RobotCovariances({t}).front()));
}

TEST(NetworkSmootherCovarianceTest, DenseSvdAgreesWithSparseQr) {
  SceneOptions scene_options;
  scene_options.laps = 1;
  scene_options.step_m = 0.25;
  scene_options.num_cameras = 3;
  scene_options.seed = 6;
  const Scene scene = MakeScene(scene_options);
  SmootherOptions qr;
  qr.measurements = SmootherMeasurements::kRelativePoses;
  SmootherOptions svd = qr;
  svd.covariance_algorithm = SmootherCovarianceAlgorithm::kDenseSvd;
  NetworkSmoother a(scene.start, Mat3::Zero(), scene.t0_ns, nullptr, qr);
  NetworkSmoother b(scene.start, Mat3::Zero(), scene.t0_ns, nullptr, svd);
  FeedScene(scene, a);
  FeedScene(scene, b);
  ASSERT_TRUE(a.Solve().covariance_ok);
  ASSERT_TRUE(b.Solve().covariance_ok);
  for (int cam : a.Cameras()) {
    EXPECT_LT((a.CameraCovariance(cam) - b.CameraCovariance(cam)).norm(),
              1e-6 * b.CameraCovariance(cam).norm());
  }
  EXPECT_LT((a.RobotCovariance() - b.RobotCovariance()).norm(), 1e-6 * b.RobotCovariance().norm());
}

TEST(NetworkSmootherCovarianceTest, ASingularHessianNamesTheBlockItStoppedAt) {
  // Free intrinsics with no prior that no corner measures: the Hessian is singular in them,
  // and the failure says at which block the factorization stopped.
  SceneOptions scene_options;
  scene_options.laps = 1;
  scene_options.step_m = 0.25;
  scene_options.num_cameras = 2;
  scene_options.seed = 3;
  const Scene scene = MakeScene(scene_options);
  SmootherOptions options;
  options.intrinsics = SmootherIntrinsics::kFree;
  NetworkSmoother smoother(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, options);
  FeedScene(scene, smoother, {1});  // camera 1 without corners
  const SmootherSummary summary = smoother.Solve();
  EXPECT_FALSE(summary.covariance_ok);
  EXPECT_NE(summary.message.find("not positive definite"), std::string::npos) << summary.message;
  EXPECT_NE(summary.message.find("first dependent block in elimination order: camera 1's "
                                 "intrinsics"),
            std::string::npos)
      << summary.message;
  try {
    smoother.RobotCamerasCovariance({0});
    ADD_FAILURE() << "a singular Hessian gave covariances";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("camera 1's intrinsics"), std::string::npos) << e.what();
  }
  // The calibration's prior is information enough.
  SmootherOptions with_prior = options;
  with_prior.intrinsics = SmootherIntrinsics::kFreeWithPrior;
  NetworkSmoother priored(scene.start, Mat3::Zero(), scene.t0_ns, &scene.target, with_prior);
  FeedScene(scene, priored, {1});
  EXPECT_TRUE(priored.Solve().covariance_ok);
  EXPECT_NO_THROW(priored.RobotCamerasCovariance({0, 1}));
}

}  // namespace
}  // namespace camnet
