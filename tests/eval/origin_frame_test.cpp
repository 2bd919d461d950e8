// The map seen from its first camera: the linear covariance of w_k = R0^T (p_k - p_0) matches
// the spread of w_k under exact box-plus draws from the joint covariance; the error does not
// move when the whole estimated map is moved rigidly; a map that is the truth moved rigidly
// has no error.

#include "camnet/eval/origin_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <random>

#include "camnet/eval/nees.h"
#include "camnet/geometry/so3.h"

namespace camnet {
namespace {

Pose3 MakePose(const Vec3& t, const Vec3& rotvec) {
  Pose3 T = Pose3::Identity();
  T.linear() = ExpSO3(rotvec);
  T.translation() = t;
  return T;
}

struct Fixture {
  GroundTruth truth;
  MapEstimate map;
  Eigen::MatrixXd joint;
};

Fixture ThreeCameras() {
  Fixture f;
  const std::vector<Pose3> poses = {MakePose({1.0, 2.0, 2.1}, {2.0, 0.3, 0.1}),
                                    MakePose({9.0, 4.0, 2.0}, {1.9, -0.2, 1.2}),
                                    MakePose({3.0, 12.0, 2.2}, {2.2, 0.1, -0.7})};
  for (int i = 0; i < 3; ++i) {
    f.truth.cameras.push_back(CameraTruth{i + 10, poses[i], CameraModel{}});
    CameraPoseEstimate e;
    e.cam = i + 10;
    e.T_world_cam = MakePose(poses[i].translation() + Vec3(0.02 * i, -0.01, 0.005),
                             LogSO3(poses[i].linear()) + Vec3(0.0, 0.001 * i, 0.004));
    f.map.cameras.push_back(e);
  }
  // A joint covariance with strong cross terms: the cameras share the origin's yaw error.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(18, 18);
  for (int i = 0; i < 18; ++i) {
    for (int j = 0; j < 18; ++j) A(i, j) = 0.002 * g(rng);
  }
  // A turn of the whole map about the first camera by one uncertain angle (sigma 0.01 rad:
  // small enough for its second-order terms to stay below the ellipses' minor axes).
  Eigen::VectorXd shared = Eigen::VectorXd::Zero(18);
  for (int c = 0; c < 3; ++c) {
    const Vec3 arm = poses[c].translation() - poses[0].translation();
    shared.segment<3>(6 * c) = 0.01 * Vec3::UnitZ().cross(arm);
    shared(6 * c + 5) = 0.01;
  }
  f.joint =
      A * A.transpose() + shared * shared.transpose() + 1e-6 * Eigen::MatrixXd::Identity(18, 18);
  for (int c = 0; c < 3; ++c) f.map.cameras[c].covariance = f.joint.block<6, 6>(6 * c, 6 * c);
  return f;
}

TEST(OriginFrame, LinearCovarianceMatchesExactDraws) {
  const Fixture f = ThreeCameras();
  const OriginFrameMetrics m = ComputeOriginFrameMetrics(f.truth, f.map, f.joint, 10);
  ASSERT_EQ(m.cameras.size(), 2u);
  const Eigen::MatrixXd L = f.joint.llt().matrixL();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  constexpr int kDraws = 20000;
  for (int k : {1, 2}) {
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> samples;
    const Pose3& T0 = f.map.cameras[0].T_world_cam;
    const Vec3 w_hat = f.map.cameras[k].T_world_cam.translation() - T0.translation();
    for (int d = 0; d < kDraws; ++d) {
      Eigen::VectorXd z(18);
      for (int i = 0; i < 18; ++i) z(i) = g(rng);
      const Eigen::VectorXd xi = L * z;
      const Mat3 R0 = ExpSO3(xi.segment<3>(3)) * T0.linear();
      const Vec3 p0 = T0.translation() + xi.segment<3>(0);
      const Vec3 pk = f.map.cameras[k].T_world_cam.translation() + xi.segment<3>(6 * k);
      // w_k in world axes at the estimated R0.
      const Vec3 w = T0.linear() * (R0.transpose() * (pk - p0));
      samples.push_back((w - w_hat).head<2>());
      mean += samples.back() / kDraws;
    }
    for (const Eigen::Vector2d& s : samples)
      cov += (s - mean) * (s - mean).transpose() / (kDraws - 1);
    const double area = 9.0 * M_PI * std::sqrt(cov.determinant());
    EXPECT_NEAR(m.cameras[k - 1].sigma3_area_m2 / area, 1.0, 0.05) << "camera " << k;
  }
}

// A map whose only uncertainty is one turn of the whole of it about its first camera: large
// arcs in the world frame, nothing relative to the first camera.
TEST(OriginFrame, ATurnOfTheWholeMapIsNoUncertaintyInItsOwnFrame) {
  Fixture f = ThreeCameras();
  Eigen::VectorXd turn = Eigen::VectorXd::Zero(18);
  for (int c = 0; c < 3; ++c) {
    const Vec3 arm =
        f.map.cameras[c].T_world_cam.translation() - f.map.cameras[0].T_world_cam.translation();
    turn.segment<3>(6 * c) = 0.05 * Vec3::UnitZ().cross(arm);
    turn(6 * c + 5) = 0.05;
  }
  const Eigen::MatrixXd joint = turn * turn.transpose() + 1e-12 * Eigen::MatrixXd::Identity(18, 18);
  const OriginFrameMetrics m = ComputeOriginFrameMetrics(f.truth, f.map, joint, 10);
  const Mat6 world = joint.block<6, 6>(12, 12);
  const double world_area = EllipseArea3Sigma(world + 1e-4 * Mat6::Identity());
  EXPECT_GT(world_area, 0.0);
  EXPECT_LT(m.cameras[1].sigma3_area_m2, 1e-6 * world_area / 1e-2);
}

TEST(OriginFrame, ARigidMotionOfTheMapChangesNoError) {
  Fixture f = ThreeCameras();
  const OriginFrameMetrics before = ComputeOriginFrameMetrics(f.truth, f.map, f.joint, 10);
  const Pose3 move = MakePose({5.0, -3.0, 0.2}, {0.05, -0.02, 0.9});
  for (CameraPoseEstimate& c : f.map.cameras) c.T_world_cam = move * c.T_world_cam;
  const OriginFrameMetrics after = ComputeOriginFrameMetrics(f.truth, f.map, f.joint, 10);
  for (std::size_t i = 0; i < before.cameras.size(); ++i) {
    EXPECT_GT(before.cameras[i].position_error_m, 1e-3);
    EXPECT_NEAR(after.cameras[i].position_error_m, before.cameras[i].position_error_m, 1e-12);
  }
  // The truth moved rigidly is a perfect map.
  for (int c = 0; c < 3; ++c) f.map.cameras[c].T_world_cam = move * f.truth.cameras[c].T_world_cam;
  const OriginFrameMetrics exact = ComputeOriginFrameMetrics(f.truth, f.map, f.joint, 11);
  EXPECT_EQ(exact.origin_cam, 11);
  ASSERT_EQ(exact.cameras.size(), 2u);
  EXPECT_EQ(exact.cameras[0].cam, 10);
  EXPECT_NEAR(exact.position_rmse_m, 0.0, 1e-12);
}

TEST(OriginFrame, RefusesAMismatchedCovarianceOrAnUnknownOrigin) {
  const Fixture f = ThreeCameras();
  EXPECT_THROW(ComputeOriginFrameMetrics(f.truth, f.map, Eigen::MatrixXd::Identity(12, 12), 10),
               std::invalid_argument);
  EXPECT_THROW(ComputeOriginFrameMetrics(f.truth, f.map, f.joint, 99), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
