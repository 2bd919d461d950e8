// The planner's measurement model: z = T_cam_robot and the placement of a new camera, with
// their Jacobians checked against central differences on the seam's tangents, and the
// predicted image noise checked against sigma^2 (J^T J)^-1 of the projected target corners
// differentiated numerically (not through the pose estimator).

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>

#include "camnet/explore/visit_model.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "camnet/target/target_config.h"
#include "camnet/world/visibility.h"
#include "camnet/world/world_camera.h"
#include "test_support.h"

namespace camnet {
namespace {

Pose2 RobotAt(double x, double y, double theta) { return Pose2{x, y, theta}; }

Pose3 CameraAbove(const Pose2& robot, double height, double offset, double azimuth) {
  const Vec3 at(robot.x, robot.y, 0.5);
  const Vec3 from = at + Vec3(offset * std::cos(azimuth), offset * std::sin(azimuth), height);
  return LookAtPose(from, at);
}

Vec3 RobotPlus(const Pose2& r, const Vec3& d) {
  return Vec3(r.x + d(0), r.y + d(1), r.theta + d(2));
}

TEST(VisitModel, MeasurementJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 r = RobotAt(5 * u(rng), 5 * u(rng), 3 * u(rng));
    const Pose3 c = CameraAbove(RobotAt(r.x + u(rng), r.y + u(rng), 0), 2.0, 1.5, 3 * u(rng));
    const VisitJacobians J = VisitMeasurementJacobians(r, c);
    const Pose3 z = PredictVisitMeasurement(r, c);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vec3 d = Vec3::Zero();
      d(k) = h;
      const Vec3 p = RobotPlus(r, d), m = RobotPlus(r, -d);
      const Vec6 num = (BoxMinus(PredictVisitMeasurement(Pose2{p(0), p(1), p(2)}, c), z) -
                        BoxMinus(PredictVisitMeasurement(Pose2{m(0), m(1), m(2)}, c), z)) /
                       (2 * h);
      EXPECT_LT((num - J.robot.col(k)).norm(), 1e-6) << "robot column " << k;
    }
    for (int k = 0; k < 6; ++k) {
      Vec6 d = Vec6::Zero();
      d(k) = h;
      const Vec6 num = (BoxMinus(PredictVisitMeasurement(r, BoxPlus(c, d)), z) -
                        BoxMinus(PredictVisitMeasurement(r, BoxPlus(c, -d)), z)) /
                       (2 * h);
      EXPECT_LT((num - J.camera.col(k)).norm(), 1e-6) << "camera column " << k;
    }
  }
}

TEST(VisitModel, PlacementInvertsTheMeasurementAndItsJacobiansMatch) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 r = RobotAt(5 * u(rng), 5 * u(rng), 3 * u(rng));
    const Pose3 c = CameraAbove(RobotAt(r.x + u(rng), r.y + u(rng), 0), 2.0, 1.5, 3 * u(rng));
    const Pose3 z = PredictVisitMeasurement(r, c);
    EXPECT_LT(BoxMinus(PlaceCamera(r, z), c).norm(), 1e-12);
    const PlacementJacobians J = PlaceCameraJacobians(r, z);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vec3 d = Vec3::Zero();
      d(k) = h;
      const Vec3 p = RobotPlus(r, d), m = RobotPlus(r, -d);
      const Vec6 num = (BoxMinus(PlaceCamera(Pose2{p(0), p(1), p(2)}, z), c) -
                        BoxMinus(PlaceCamera(Pose2{m(0), m(1), m(2)}, z), c)) /
                       (2 * h);
      EXPECT_LT((num - J.robot.col(k)).norm(), 1e-6) << "robot column " << k;
    }
    for (int k = 0; k < 6; ++k) {
      Vec6 d = Vec6::Zero();
      d(k) = h;
      const Vec6 num = (BoxMinus(PlaceCamera(r, BoxPlus(z, d)), c) -
                        BoxMinus(PlaceCamera(r, BoxPlus(z, -d)), c)) /
                       (2 * h);
      EXPECT_LT((num - J.measurement.col(k)).norm(), 1e-6) << "measurement column " << k;
    }
  }
}

TEST(VisitModel, ImageNoiseIsThePixelNoiseThroughTheCornersJacobian) {
  const TargetModel target = LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  const CameraModel cam = DefaultWebcam();
  const Pose2 r = RobotAt(0.0, 0.0, 0.4);
  const Pose3 c = CameraAbove(r, 1.6, 1.5, 2.0);
  const Pose3 z = PredictVisitMeasurement(r, c);
  const double sigma = 0.3;
  const std::optional<VisitNoise> noise = PredictVisitNoise(cam, std::nullopt, target, z, sigma);
  ASSERT_TRUE(noise.has_value());
  EXPECT_GE(noise->points, 8);
  EXPECT_LT(noise->shared.norm(), 1e-15);  // known intrinsics: nothing shared

  // The corners the camera decodes, projected at z [+] xi, differentiated numerically.
  const VisibilityModel visibility(target, VisibilityOptions{});
  WorldCamera origin;
  origin.camera = cam;
  std::vector<Eigen::Vector3d> points;
  for (const ProjectedTag& t : visibility.Visible(origin, z)) {
    for (const Eigen::Vector3d& p : target.CornersInRobot(t.tag_id)) points.push_back(p);
  }
  ASSERT_EQ(static_cast<int>(points.size()), noise->points);
  auto pixels = [&](const Pose3& T) {
    Eigen::VectorXd out(2 * points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector2d uv;
      EXPECT_TRUE(cam.Project(T * points[i], &uv));
      out.segment<2>(2 * i) = uv;
    }
    return out;
  };
  Eigen::MatrixXd J(2 * points.size(), 6);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vec6 d = Vec6::Zero();
    d(k) = h;
    J.col(k) = (pixels(BoxPlus(z, d)) - pixels(BoxPlus(z, -d))) / (2 * h);
  }
  const Mat6 expected = sigma * sigma * (J.transpose() * J).inverse();
  EXPECT_LT((noise->per_image - expected).norm(), 1e-3 * expected.norm());

  // Uncertain intrinsics add a shared part that is positive semi-definite and grows with them.
  Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics> K =
      Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>::Zero();
  K.diagonal().head<4>() << 36, 36, 16, 16;  // 6 px focal, 4 px principal point
  const std::optional<VisitNoise> with = PredictVisitNoise(cam, K, target, z, sigma);
  ASSERT_TRUE(with.has_value());
  EXPECT_LT((with->per_image - noise->per_image).norm(), 1e-9 * expected.norm());
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(with->shared);
  EXPECT_GT(eig.eigenvalues().maxCoeff(), 0.0);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
  const std::optional<VisitNoise> more = PredictVisitNoise(cam, 4.0 * K, target, z, sigma);
  EXPECT_NEAR(more->shared.trace(), 4.0 * with->shared.trace(), 1e-6 * with->shared.trace());
}

TEST(VisitModel, NoNoiseWhereTheTargetIsOutOfView) {
  const TargetModel target = LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  const Pose2 r = RobotAt(0.0, 0.0, 0.0);
  Pose3 c = CameraAbove(r, 1.9, 1.5, 0.0);
  c = Compose(c, Pose3(Eigen::AngleAxisd(3.0, Vec3::UnitY())));  // looking away
  EXPECT_FALSE(
      PredictVisitNoise(DefaultWebcam(), std::nullopt, target, PredictVisitMeasurement(r, c), 0.3)
          .has_value());
}

}  // namespace
}  // namespace camnet
