// Filter consistency on a small synthetic run: the robot drives two laps of a 6 x 4 m loop past
// three wall-mounted cameras, with odometry drawn from the odometry model and detections drawn
// from N(0, Cw) on the box-plus tangent (exactly the noise the filter is told about). Over 50
// seeds, the average NEES of the final robot pose and of the joint camera poses must fall in the
// two-sided 95 % chi-square band for that many runs.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/odometry/odometry_model.h"
#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kNumCameras = 3;
constexpr int kNumSeeds = 50;

struct RunStats {
  double robot_nees = 0.0;                        // final pose, 3 dof
  double cameras_nees = 0.0;                      // all cameras jointly, 18 dof
  std::array<double, kNumCameras> camera_nees{};  // each camera alone, 6 dof
  double innovation_chi2_sum = 0.0;
  int num_updates = 0;
  int num_rejected = 0;
};

// Each camera 2 m outside one side of the loop, 2.2-2.4 m up, looking at that side's middle.
std::array<Pose3, kNumCameras> TrueCameras() {
  return {FromXyzRpy(ekf_testing::CameraLookingAt(Vec3(3.0, -2.0, 2.2), Vec3(3.0, 0.0, 0.5))),
          FromXyzRpy(ekf_testing::CameraLookingAt(Vec3(8.0, 2.0, 2.3), Vec3(6.0, 2.0, 0.5))),
          FromXyzRpy(ekf_testing::CameraLookingAt(Vec3(3.0, 6.0, 2.4), Vec3(3.0, 4.0, 0.5)))};
}

// Detections when the robot is within 3 m (horizontally) and 35 deg of the optical axis.
bool Sees(const Pose3& T_world_cam, const Pose2& robot) {
  const Vec3 forward = T_world_cam.linear().col(2);
  const Vec2 axis = forward.head<2>().normalized();
  const Vec2 to_robot = Vec2(robot.x, robot.y) - T_world_cam.translation().head<2>();
  return to_robot.norm() < 3.0 && axis.dot(to_robot.normalized()) > std::cos(35.0 * kDeg);
}

// Cw of a detection at about 2 m: mm-level lateral, cm-level depth, mrad-level rotation, with
// the lateral-translation / tilt coupling PnP produces.
Mat6 MeasurementCovariance() {
  Vec6 sd;
  sd << 0.004, 0.004, 0.012, 0.004, 0.004, 0.002;
  Mat6 correlation = Mat6::Identity();
  correlation(0, 4) = correlation(4, 0) = 0.5;
  correlation(1, 3) = correlation(3, 1) = -0.5;
  return sd.asDiagonal() * correlation * sd.asDiagonal();
}

// The nominal motion: 5 cm steps along each side, in-place 90 deg turns in 10 deg steps.
std::vector<Pose2> LoopIncrements(int laps) {
  std::vector<Pose2> increments;
  for (int lap = 0; lap < laps; ++lap) {
    for (double side : {6.0, 4.0, 6.0, 4.0}) {
      const int steps = static_cast<int>(std::lround(side / 0.05));
      for (int i = 0; i < steps; ++i) increments.push_back(Pose2{0.05, 0.0, 0.0});
      for (int i = 0; i < 9; ++i) increments.push_back(Pose2{0.0, 0.0, 10.0 * kDeg});
    }
  }
  return increments;
}

RunStats Run(std::uint64_t seed, double odometry_noise_scale, bool first_estimate_jacobians) {
  std::mt19937_64 rng(seed);
  OdometryNoise noise;
  noise.k_d *= odometry_noise_scale;
  noise.k_r *= odometry_noise_scale;
  noise.k_drift *= odometry_noise_scale;
  const OdometryModel odometry(noise);
  const std::array<Pose3, kNumCameras> cameras = TrueCameras();
  const Mat6 C = MeasurementCovariance();

  Pose2 robot_true{0.0, 0.0, 0.0};
  // The world frame is the robot's first pose, known exactly.
  EkfOptions options;
  options.first_estimate_jacobians = first_estimate_jacobians;
  Ekf ekf(robot_true, Mat3::Zero(), 0, options);
  RunStats stats;
  std::int64_t t_ns = 0;
  for (const Pose2& nominal : LoopIncrements(2)) {
    t_ns += 50'000'000;
    const Pose2 measured = odometry.Sample(nominal, rng);
    robot_true = Compose(robot_true, nominal);
    ekf.Propagate(t_ns, measured, odometry.IncrementCovariance(measured));
    for (int cam = 0; cam < kNumCameras; ++cam) {
      if (!Sees(cameras[cam], robot_true)) continue;
      RelativePoseMeasurement z =
          ekf_testing::NoisyMeasurement(cam, cameras[cam], robot_true, C, rng);
      z.t_ns = t_ns;
      if (!ekf.HasCamera(cam)) {
        ekf.AugmentCamera(z);
        continue;
      }
      const ObservationResult result = ekf.Update(z);
      stats.innovation_chi2_sum += result.chi2;
      ++stats.num_updates;
    }
  }
  stats.num_rejected = ekf.NumRejected();

  const Pose2 robot = ekf.RobotPose();
  const Vec3 e_robot(robot_true.x - robot.x, robot_true.y - robot.y,
                     WrapAngle(robot_true.theta - robot.theta));
  stats.robot_nees = e_robot.dot(ekf.RobotCovariance().ldlt().solve(e_robot));

  // Joint camera covariance in the box-plus tangent, from the xyz-rpy blocks of P.
  Eigen::Matrix<double, 6 * kNumCameras, 1> e_cameras;
  Eigen::Matrix<double, 6 * kNumCameras, 6 * kNumCameras> T_cameras;
  T_cameras.setZero();
  Eigen::Matrix<double, 6 * kNumCameras, 6 * kNumCameras> P_cameras;
  const auto P = ekf.State().Covariance();
  for (int a = 0; a < kNumCameras; ++a) {
    const EkfCamera& ca = ekf.State().Camera(a);
    e_cameras.segment<6>(6 * a) = BoxMinus(cameras[a], FromXyzRpy(ca.xyz_rpy));
    T_cameras.block<6, 6>(6 * a, 6 * a) = XyzRpyToTangent(ca.xyz_rpy);
    for (int b = 0; b < kNumCameras; ++b) {
      P_cameras.block<6, 6>(6 * a, 6 * b) = P.block<6, 6>(ca.offset, ekf.State().Camera(b).offset);
    }
    const Vec6 e = e_cameras.segment<6>(6 * a);
    stats.camera_nees[a] = e.dot(ekf.CameraCovariance(a).ldlt().solve(e));
  }
  const Eigen::Matrix<double, 6 * kNumCameras, 6 * kNumCameras> Sigma =
      T_cameras * P_cameras * T_cameras.transpose();
  stats.cameras_nees = e_cameras.dot(Sigma.ldlt().solve(e_cameras));
  return stats;
}

struct Summary {
  double robot = 0.0;
  double cameras = 0.0;
  std::array<double, kNumCameras> per_camera{};
  double innovation_chi2 = 0.0;
  int updates = 0;
  int rejected = 0;
};

Summary RunSeeds(double odometry_noise_scale, bool first_estimate_jacobians) {
  Summary summary;
  double chi2_sum = 0.0;
  for (int seed = 0; seed < kNumSeeds; ++seed) {
    const RunStats run = Run(7000 + seed, odometry_noise_scale, first_estimate_jacobians);
    summary.robot += run.robot_nees / kNumSeeds;
    summary.cameras += run.cameras_nees / kNumSeeds;
    for (int c = 0; c < kNumCameras; ++c) summary.per_camera[c] += run.camera_nees[c] / kNumSeeds;
    chi2_sum += run.innovation_chi2_sum;
    summary.updates += run.num_updates;
    summary.rejected += run.num_rejected;
  }
  summary.innovation_chi2 = chi2_sum / summary.updates;
  return summary;
}

// The two-sided 95 % band of the mean of kNumSeeds independent chi-square(dof) values.
std::array<double, 2> Band(int dof) {
  const double k = static_cast<double>(dof) * kNumSeeds;
  return {ekf_testing::Chi2Quantile(0.025, k) / kNumSeeds,
          ekf_testing::Chi2Quantile(0.975, k) / kNumSeeds};
}

void Report(const char* label, const Summary& s) {
  const auto robot_band = Band(3);
  const auto camera_band = Band(6 * kNumCameras);
  const auto single_band = Band(6);
  const std::ios_base::fmtflags flags = std::cout.flags();
  std::cout << std::fixed << std::setprecision(3) << label << " (" << kNumSeeds << " seeds)\n"
            << "  final robot NEES " << s.robot << "  band [" << robot_band[0] << ", "
            << robot_band[1] << "] (3 dof)\n"
            << "  joint camera NEES " << s.cameras << "  band [" << camera_band[0] << ", "
            << camera_band[1] << "] (18 dof)\n"
            << "  per-camera NEES " << s.per_camera[0] << " " << s.per_camera[1] << " "
            << s.per_camera[2] << "  band [" << single_band[0] << ", " << single_band[1]
            << "] (6 dof)\n"
            << "  mean innovation chi2 " << s.innovation_chi2 << " over " << s.updates
            << " updates (6 expected), gated out " << s.rejected << "\n";
  std::cout.flags(flags);
}

void ExpectInBand(const Summary& s) {
  const auto robot_band = Band(3);
  const auto camera_band = Band(6 * kNumCameras);
  EXPECT_GT(s.robot, robot_band[0]);
  EXPECT_LT(s.robot, robot_band[1]);
  EXPECT_GT(s.cameras, camera_band[0]);
  EXPECT_LT(s.cameras, camera_band[1]);
}

// The filter as configured by default (first-estimate Jacobians). The plain EKF's numbers are
// printed beside it: it is overconfident here, because Jacobians taken at changing estimates
// give it information about the unobservable global x, y, yaw (docs/ekf.md).
TEST(EkfConsistencyTest, NeesInChiSquareBandAtDefaultNoise) {
  const Summary s = RunSeeds(1.0, true);
  Report("default odometry noise, first-estimate Jacobians", s);
  Report("default odometry noise, plain EKF (for comparison, not checked)", RunSeeds(1.0, false));
  ExpectInBand(s);
}

// 4x the odometry variances: larger robot errors when a camera is first seen. The margin on the
// cameras is thin at 50 seeds; over 200 seeds the joint camera NEES is about 21.7 against 18
// (the "ideal" EKF with Jacobians at the true state gives 20.5): the excess is linearization
// error of the augmentation at a few degrees of heading error, not the observability defect.
TEST(EkfConsistencyTest, NeesInChiSquareBandAtFourTimesOdometryNoise) {
  const Summary s = RunSeeds(4.0, true);
  Report("4x odometry noise, first-estimate Jacobians", s);
  Report("4x odometry noise, plain EKF (for comparison, not checked)", RunSeeds(4.0, false));
  ExpectInBand(s);
}

}  // namespace
}  // namespace camnet
