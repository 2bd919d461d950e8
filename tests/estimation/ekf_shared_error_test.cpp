// The calibration's error is one error per camera, not per image. The conversions between a
// measurement's tangent and a rigid error of the camera frame against numeric Jacobians; and,
// Monte Carlo over seeds with a fresh constant bias per run, the filter that models it as a
// camera bias is consistent where the one that adds it to every C_w is not.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <random>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

using ekf_testing::NumericJacobian;
using ekf_testing::RandomCovariance;
using ekf_testing::SampleGaussian;
using ekf_testing::WorstRowRelativeError;

// Delta = (Exp(phi), dt) as a transform.
Pose3 RigidError(const Vec6& dt_phi) {
  Pose3 D = Pose3::Identity();
  D.linear() = ExpSO3(dt_phi.tail<3>());
  D.translation() = dt_phi.head<3>();
  return D;
}

// (dt, phi) of a transform near the identity.
Vec6 RigidErrorCoordinates(const Pose3& D) {
  Vec6 v;
  v << D.translation(), LogSO3(D.linear());
  return v;
}

TEST(EkfSharedErrorTest, ConversionsMatchNumericJacobians) {
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    Vec6 z_xyz_rpy;
    z_xyz_rpy << ekf_testing::Uniform(rng, -1, 1), ekf_testing::Uniform(rng, -1, 1),
        ekf_testing::Uniform(rng, 1, 3), ekf_testing::Uniform(rng, -3, 3),
        ekf_testing::Uniform(rng, -1.4, 1.4), ekf_testing::Uniform(rng, -3, 3);
    const Pose3 z = FromXyzRpy(z_xyz_rpy);
    // b -> the rigid error Delta with Delta * z = z [+] b.
    const auto delta_of_b = [&](const Vec6& b) {
      return RigidErrorCoordinates(BoxPlus(z, b) * Inverse(z));
    };
    const Mat6 N_numeric = NumericJacobian<6, 6>(delta_of_b, 1e-4);
    worst =
        std::max(worst, WorstRowRelativeError(MeasurementTangentToCameraFrameError(z), N_numeric));
    // (dt, phi) -> T_world_cam * Delta [-] T_world_cam.
    const Pose3 T_world_cam = Inverse(z);
    const auto tangent_of_delta = [&](const Vec6& dt_phi) {
      return BoxMinus(T_world_cam * RigidError(dt_phi), T_world_cam);
    };
    const Mat6 J_numeric = NumericJacobian<6, 6>(tangent_of_delta, 1e-4);
    worst = std::max(worst,
                     WorstRowRelativeError(CameraFrameErrorToWorldTangent(T_world_cam), J_numeric));
  }
  std::cout << "shared-error conversions vs numeric: worst row-relative error " << worst << "\n";
  EXPECT_LT(worst, 1e-6);
}

struct RunNees {
  double camera = 0.0;
  double robot = 0.0;
};

// One run: a camera with a constant rigid error Delta ~ N(0, B) of its frame, a robot that
// drives 30 short legs in front of it (odometry known well, so the camera is learned from its
// own detections), measurements Delta * T_cam_robot [+] nu. Cw given to the filter is the
// per-image covariance plus the bias's part in that measurement's tangent, with the latter as
// the shared part.
RunNees OneRun(SharedErrorModel model, std::uint64_t seed, const Mat6& B, const Mat6& C) {
  std::mt19937_64 rng(seed);
  const Vec6 camera = ekf_testing::CameraLookingAt(Vec3(2.5, 0.0, 2.2), Vec3(0.0, 0.0, 0.5));
  const Pose3 T_world_cam = FromXyzRpy(camera);
  const Pose3 Delta = RigidError(SampleGaussian<6>(B, rng));
  EkfOptions options;
  options.shared_error = model;
  options.gate_chi2 = 1e12;  // every detection used: the test is about the covariance
  Pose2 truth{0.0, 0.0, 0.0};
  Ekf ekf(truth, Mat3::Zero(), 0, options);
  const Mat3 Q = Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal();
  auto measure = [&](std::int64_t t) {
    RelativePoseMeasurement z;
    z.cam = 0;
    z.t_ns = t;
    const Pose3 h = Inverse(T_world_cam) * Lift(truth);
    z.T_cam_robot = BoxPlus(Delta * h, SampleGaussian<6>(C, rng));
    const Mat6 N_inv = MeasurementTangentToCameraFrameError(z.T_cam_robot).inverse();
    Observation o;
    o.shared_covariance = N_inv * B * N_inv.transpose();
    o.shared_covariance = 0.5 * (o.shared_covariance + o.shared_covariance.transpose()).eval();
    z.covariance = C + o.shared_covariance;
    o.measurement = z;
    return o;
  };
  ekf.AddCamera(measure(0), nullptr);
  for (int k = 1; k <= 30; ++k) {
    const Pose2 u{0.04, 0.0, (k % 6 < 3) ? 0.1 : -0.1};
    const Eigen::Vector3d w = SampleGaussian<3>(Q, rng);
    truth = Compose(truth, Pose2{u.x + w[0], u.y + w[1], u.theta + w[2]});
    ekf.Propagate(k, u, Q);
    ekf.Observe(measure(k));
  }
  RunNees r;
  const Vec6 e_c = BoxMinus(ekf.CameraPose(0), T_world_cam);
  r.camera = e_c.dot(ekf.CameraCovariance(0).ldlt().solve(e_c));
  const Pose2 p = ekf.RobotPose();
  const Eigen::Vector3d e_r(p.x - truth.x, p.y - truth.y, WrapAngle(p.theta - truth.theta));
  r.robot = e_r.dot(ekf.RobotCovariance().ldlt().solve(e_r));
  return r;
}

TEST(EkfSharedErrorTest, ModellingTheCalibrationAsACameraBiasIsConsistent) {
  std::mt19937_64 rng(21);
  // The bias dominates one image's noise, as on the office scenario (cm and mrad vs mm).
  Vec6 scale;
  scale << 1.0, 1.0, 1.0, 0.5, 0.5, 0.5;  // rotations in rad, half the translations in m
  const Mat6 B = scale.asDiagonal() * RandomCovariance<6>(rng, 0.01, 0.02) * scale.asDiagonal();
  Mat6 C = Mat6::Zero();
  C.diagonal() << 4e-6, 4e-6, 4e-5, 4e-6, 4e-6, 1e-6;
  constexpr int kSeeds = 300;
  RunNees bias, per_measurement, in_state;
  for (int s = 0; s < kSeeds; ++s) {
    const RunNees a = OneRun(SharedErrorModel::kCameraBias, 900 + s, B, C);
    const RunNees b = OneRun(SharedErrorModel::kPerMeasurement, 900 + s, B, C);
    const RunNees c = OneRun(SharedErrorModel::kCameraBiasInState, 900 + s, B, C);
    bias.camera += a.camera / kSeeds;
    bias.robot += a.robot / kSeeds;
    per_measurement.camera += b.camera / kSeeds;
    per_measurement.robot += b.robot / kSeeds;
    in_state.camera += c.camera / kSeeds;
    in_state.robot += c.robot / kSeeds;
  }
  std::cout << "camera NEES (6 expected): bias " << bias.camera << ", per measurement "
            << per_measurement.camera << ", bias in state " << in_state.camera
            << "; robot NEES (3): " << bias.robot << ", " << per_measurement.robot << ", "
            << in_state.robot << " (" << kSeeds << " seeds)\n";
  const double lo6 = ekf_testing::Chi2Quantile(0.005, 6.0 * kSeeds) / kSeeds;
  const double hi6 = ekf_testing::Chi2Quantile(0.995, 6.0 * kSeeds) / kSeeds;
  const double lo3 = ekf_testing::Chi2Quantile(0.005, 3.0 * kSeeds) / kSeeds;
  const double hi3 = ekf_testing::Chi2Quantile(0.995, 3.0 * kSeeds) / kSeeds;
  EXPECT_GT(bias.camera, lo6);
  EXPECT_LT(bias.camera, hi6);
  EXPECT_GT(bias.robot, lo3);
  EXPECT_LT(bias.robot, hi3);
  // Averaging the shared error away: the paper's treatment is far overconfident.
  EXPECT_GT(per_measurement.camera, 2.0 * hi6);
}

}  // namespace
}  // namespace camnet
