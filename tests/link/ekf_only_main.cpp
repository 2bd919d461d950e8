// A program that filters on the robot with the paper's EKF alone: it links camnet_ekf and
// nothing else of camnet. tests/link/check_ekf_only.sh checks that no Ceres, OpenCV or
// AprilTag code came with it; the run itself checks the filter works (a camera placed from one
// measurement, then the robot relocalized by a second one).

#include <cmath>
#include <cstdio>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/geometry/pose3.h"

int main() {
  using namespace camnet;
  Ekf ekf(Pose2{0.0, 0.0, 0.0}, Mat3::Zero(), 0);
  const Mat3 Q = Mat3::Identity() * 1e-4;
  ekf.Propagate(1'000'000'000, Pose2{1.0, 0.0, 0.0}, Q);
  RelativePoseMeasurement z;
  z.cam = 0;
  z.t_ns = 1'000'000'000;
  Pose3 T_world_cam = Pose3::Identity();
  T_world_cam.translation() = Vec3(3.0, 0.0, 2.0);
  z.T_cam_robot = Inverse(T_world_cam) * Lift(Pose2{1.0, 0.0, 0.0});
  z.covariance = Mat6::Identity() * 1e-6;
  ekf.AddCamera(Observation{z, nullptr, Mat6::Zero()}, nullptr);
  ekf.Propagate(2'000'000'000, Pose2{1.0, 0.0, 0.0}, Q);
  const double before = ekf.RobotCovariance().trace();
  z.t_ns = 2'000'000'000;
  z.T_cam_robot = Inverse(T_world_cam) * Lift(Pose2{2.0, 0.0, 0.0});
  const ObservationResult result = ekf.Observe(Observation{z, nullptr, Mat6::Zero()});
  const double after = ekf.RobotCovariance().trace();
  std::printf("accepted %d, robot covariance trace %.3g -> %.3g\n", result.accepted, before, after);
  return result.accepted && after < before && std::abs(ekf.RobotPose().x - 2.0) < 1e-3 ? 0 : 1;
}
