// Metrics on hand-made results equal hand computations: the ATE of a trajectory with known
// offsets, the NEES of known errors, ellipse areas of known covariances, the jump a trajectory
// makes against its odometry; and NEES of errors drawn from the covariance averages the dof.

#include "camnet/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "camnet/eval/metrics_json.h"
#include "camnet/eval/nees.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"

namespace camnet {
namespace {

constexpr double kPi = std::numbers::pi;

// Ground truth: the robot drives along x at 1 m per step, cameras 0, 1, 2 at known poses.
GroundTruth MakeTruth() {
  GroundTruth truth;
  for (int k = 0; k <= 10; ++k) truth.robot.push_back({k * 1'000'000'000LL, Pose2{1.0 * k, 0, 0}});
  for (int cam = 0; cam < 3; ++cam) {
    CameraTruth c;
    c.cam = cam;
    c.T_world_cam.linear() = ExpSO3(Vec3(0.3 * cam, -1.2, 0.5));
    c.T_world_cam.translation() = Vec3(4.0 * cam, 2.0, 2.2);
    truth.cameras.push_back(c);
  }
  return truth;
}

MapEstimate MakeEstimate(const GroundTruth& truth) {
  MapEstimate map;
  map.source = "test";
  for (const StampedPose2& p : truth.robot) map.trajectory.push_back(p);
  map.final_robot.t_ns = map.trajectory.back().t_ns;
  map.final_robot.pose = map.trajectory.back().pose;
  map.final_robot.covariance = Mat3::Identity();
  for (const CameraTruth& t : truth.cameras) {
    CameraPoseEstimate c;
    c.cam = t.cam;
    c.T_world_cam = t.T_world_cam;
    c.covariance = Mat6::Identity() * 1e-2;
    map.cameras.push_back(c);
  }
  return map;
}

TEST(TrajectoryMetrics, AteOfAKnownOffsetIsThatOffset) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map = MakeEstimate(truth);
  for (StampedPose2& p : map.trajectory) p.pose.y += 0.3;
  map.final_robot.pose = map.trajectory.back().pose;
  const MapMetrics m = ComputeMapMetrics(truth, map);
  EXPECT_EQ(m.robot.num_poses, 11);
  EXPECT_NEAR(m.robot.ate_rmse_m, 0.3, 1e-15);
  EXPECT_NEAR(m.robot.ate_max_m, 0.3, 1e-15);
  EXPECT_NEAR(m.robot.final_position_error_m, 0.3, 1e-15);
}

TEST(TrajectoryMetrics, AteIsTheRootMeanSquareOfMixedOffsets) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map = MakeEstimate(truth);
  // Offsets of 0.3 m (x) on even poses, 0.4 m (y) on odd ones: sqrt((6 * 0.09 + 5 * 0.16) / 11).
  for (std::size_t i = 0; i < map.trajectory.size(); ++i) {
    (i % 2 == 0 ? map.trajectory[i].pose.x : map.trajectory[i].pose.y) += i % 2 == 0 ? 0.3 : 0.4;
  }
  map.final_robot.pose = map.trajectory.back().pose;
  const MapMetrics m = ComputeMapMetrics(truth, map);
  EXPECT_NEAR(m.robot.ate_rmse_m, std::sqrt((6 * 0.09 + 5 * 0.16) / 11.0), 1e-15);
  EXPECT_NEAR(m.robot.ate_max_m, 0.4, 1e-15);
}

// A curved drive and a map moved by a planar rigid motion (turn `angle` about the origin, then
// shift): the aligned ATE and camera RMSE undo exactly that motion.
GroundTruth CurvedTruth() {
  GroundTruth truth = MakeTruth();
  truth.robot.clear();
  for (int k = 0; k < 40; ++k) {
    const double s = 0.1 * k;
    truth.robot.push_back(
        {k * 1'000'000'000LL, Pose2{5.0 * std::cos(s) + s, 3.0 * std::sin(1.3 * s), 0.0}});
  }
  return truth;
}

Vec2 MovePlanar(double angle, const Vec2& shift, double x, double y) {
  return Vec2(std::cos(angle) * x - std::sin(angle) * y,
              std::sin(angle) * x + std::cos(angle) * y) +
         shift;
}

TEST(TrajectoryMetrics, AlignedAteUndoesARigidPlanarMotionOfTheWholeMap) {
  const GroundTruth truth = CurvedTruth();
  MapEstimate map = MakeEstimate(truth);
  const double angle = 0.2;
  const Vec2 shift(1.5, -0.7);
  for (StampedPose2& p : map.trajectory) {
    const Vec2 q = MovePlanar(angle, shift, p.pose.x, p.pose.y);
    p.pose.x = q.x();
    p.pose.y = q.y();
  }
  for (CameraPoseEstimate& c : map.cameras) {
    auto t = c.T_world_cam.translation();
    const Vec2 q = MovePlanar(angle, shift, t.x(), t.y());
    t.x() = q.x();
    t.y() = q.y();
  }
  const MapMetrics m = ComputeMapMetrics(truth, map);
  EXPECT_GT(m.robot.ate_rmse_m, 1.0);
  EXPECT_NEAR(m.robot.ate_aligned_rmse_m, 0.0, 1e-9);
  ASSERT_TRUE(m.robot.alignment.has_value());
  EXPECT_NEAR(m.robot.alignment->theta, -angle, 1e-12);
  EXPECT_GT(m.camera_position_rmse_m, 1.0);
  EXPECT_NEAR(m.camera_position_rmse_aligned_m, 0.0, 1e-9);
}

TEST(TrajectoryMetrics, AlignedAteIsTheSmallestOverEveryRigidPlanarMotion) {
  const GroundTruth truth = CurvedTruth();
  MapEstimate map = MakeEstimate(truth);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (StampedPose2& p : map.trajectory) {
    const Vec2 q = MovePlanar(-0.4, Vec2(0.3, 2.0), p.pose.x, p.pose.y);
    p.pose.x = q.x() + noise(rng);
    p.pose.y = q.y() + noise(rng);
  }
  const MapMetrics m = ComputeMapMetrics(truth, map);
  // Brute force: for each angle the best shift is the mean of truth - turned estimate.
  double best = 1e9;
  for (double a = -kPi; a < kPi; a += 1e-5) {
    Vec2 mean = Vec2::Zero();
    std::vector<Vec2> turned;
    for (std::size_t k = 0; k < truth.robot.size(); ++k) {
      turned.push_back(
          MovePlanar(a, Vec2::Zero(), map.trajectory[k].pose.x, map.trajectory[k].pose.y));
      mean += Vec2(truth.robot[k].pose.x, truth.robot[k].pose.y) - turned.back();
    }
    mean /= static_cast<double>(turned.size());
    double sum = 0.0;
    for (std::size_t k = 0; k < turned.size(); ++k) {
      sum += (turned[k] + mean - Vec2(truth.robot[k].pose.x, truth.robot[k].pose.y)).squaredNorm();
    }
    best = std::min(best, std::sqrt(sum / turned.size()));
  }
  EXPECT_NEAR(m.robot.ate_aligned_rmse_m, best, 1e-7);
  EXPECT_LT(m.robot.ate_aligned_rmse_m, m.robot.ate_rmse_m);
}

TEST(TrajectoryMetrics, EstimatesBetweenTruthSamplesAreComparedWithInterpolatedTruth) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map;
  map.source = "between";
  map.trajectory = {{500'000'000, Pose2{0.5, 0.1, 0}}, {20'000'000'000, Pose2{20, 0, 0}}};
  map.final_robot = {20'000'000'000, Pose2{20, 0, 0}, Mat3::Identity()};
  const MapMetrics m = ComputeMapMetrics(truth, map);
  // The second pose lies after the truth ends and is not compared.
  EXPECT_EQ(m.robot.num_poses, 1);
  EXPECT_NEAR(m.robot.ate_rmse_m, 0.1, 1e-15);
  EXPECT_TRUE(std::isnan(m.robot.final_nees));

  const std::optional<Pose2> mid = TruthAt({{0, Pose2{0, 0, 3.0}}, {10, Pose2{1, 2, -3.0}}}, 5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->x, 0.5, 1e-15);
  EXPECT_NEAR(mid->y, 1.0, 1e-15);
  // Along the shorter arc, through pi.
  EXPECT_NEAR(std::abs(mid->theta), kPi, 1e-12);
}

TEST(TrajectoryMetrics, FinalRobotNeesOfAKnownError) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map = MakeEstimate(truth);
  map.final_robot.pose.x += 0.2;
  map.final_robot.pose.theta = WrapAngle(map.final_robot.pose.theta - 0.05);
  map.final_robot.covariance = Vec3(0.01, 0.04, 0.0025).asDiagonal();
  const MapMetrics m = ComputeMapMetrics(truth, map);
  // (0.2^2 / 0.01) + (0.05^2 / 0.0025) = 4 + 1.
  EXPECT_NEAR(m.robot.final_nees, 5.0, 1e-12);
  EXPECT_NEAR(m.robot.final_heading_error_deg, 0.05 * 180 / kPi, 1e-12);
}

TEST(TrajectoryMetrics, MaxJumpIsTheLargestCorrectionAgainstOdometry) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map = MakeEstimate(truth);
  std::vector<OdometryRecord> odometry;
  for (const StampedPose2& p : truth.robot) {
    odometry.push_back({p.t_ns, p.t_ns == 0 ? Pose2{} : Pose2{1.0, 0, 0}});
  }
  EXPECT_NEAR(ComputeMapMetrics(truth, map, &odometry).robot.max_jump_m, 0.0, 1e-15);
  // From pose 6 on the trajectory is shifted by (0.3, 0.4): one jump of 0.5 m.
  for (std::size_t i = 6; i < map.trajectory.size(); ++i) {
    map.trajectory[i].pose.x += 0.3;
    map.trajectory[i].pose.y += 0.4;
  }
  EXPECT_NEAR(ComputeMapMetrics(truth, map, &odometry).robot.max_jump_m, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(ComputeMapMetrics(truth, map).robot.max_jump_m));
}

TEST(CameraMetrics, ErrorsAndNeesOfKnownPerturbations) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map = MakeEstimate(truth);
  // Camera 0: 0.1 m along x with sigma 0.1 -> NEES 1. Camera 1: a 2 deg rotation about the world
  // z axis with sigma 1 deg on rz -> NEES 4. Camera 2 is missing from the estimate.
  map.cameras[0].T_world_cam.translation().x() += 0.1;
  map.cameras[0].covariance = Mat6::Identity() * 0.01;
  const double angle = 2.0 * kPi / 180.0;
  map.cameras[1].T_world_cam.linear() =
      ExpSO3(Vec3(0, 0, angle)) * map.cameras[1].T_world_cam.linear();
  Vec6 sd;
  sd << 0.1, 0.1, 0.1, 0.1, 0.1, kPi / 180.0;
  map.cameras[1].covariance = sd.cwiseAbs2().asDiagonal();
  map.cameras.pop_back();

  const MapMetrics m = ComputeMapMetrics(truth, map);
  ASSERT_EQ(m.cameras.size(), 2u);
  EXPECT_EQ(m.unmapped_cameras, std::vector<int>{2});
  EXPECT_NEAR(m.cameras[0].position_error_m, 0.1, 1e-14);
  EXPECT_NEAR(m.cameras[0].orientation_error_deg, 0.0, 1e-12);
  EXPECT_NEAR(m.cameras[0].nees, 1.0, 1e-12);
  EXPECT_NEAR(m.cameras[1].position_error_m, 0.0, 1e-15);
  EXPECT_NEAR(m.cameras[1].orientation_error_deg, 2.0, 1e-12);
  EXPECT_NEAR(m.cameras[1].nees, 4.0, 1e-9);
  // The parts: camera 0's error is all in x, camera 1's all in yaw.
  EXPECT_NEAR(m.cameras[0].nees_xy, 1.0, 1e-12);
  EXPECT_NEAR(m.cameras[0].nees_z + m.cameras[0].nees_tilt + m.cameras[0].nees_yaw, 0.0, 1e-12);
  EXPECT_NEAR(m.cameras[1].nees_yaw, 4.0, 1e-9);
  EXPECT_NEAR(m.cameras[1].nees_xy + m.cameras[1].nees_z + m.cameras[1].nees_tilt, 0.0, 1e-9);
  EXPECT_NEAR(m.camera_nees_mean, 2.5, 1e-9);
  EXPECT_NEAR(m.camera_position_rmse_m, std::sqrt(0.01 / 2), 1e-14);
  EXPECT_NEAR(m.camera_position_max_m, 0.1, 1e-14);
  EXPECT_NEAR(m.camera_orientation_rmse_deg, std::sqrt(4.0 / 2), 1e-12);
  EXPECT_NEAR(m.camera_orientation_max_deg, 2.0, 1e-12);
}

TEST(CameraMetrics, JointNeesCountsTheCrossCovarianceOfTheCameras) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map = MakeEstimate(truth);
  map.cameras.pop_back();
  // Both cameras 0.1 m off along x, each with sigma 0.1 m, correlated by rho along x: the
  // pair's NEES is e^T P^-1 e = 2 / (1 + rho), where the per-camera NEES add up to 2.
  for (CameraPoseEstimate& c : map.cameras) c.T_world_cam.translation().x() += 0.1;
  const double rho = 0.9;
  Eigen::MatrixXd joint = Eigen::MatrixXd::Identity(12, 12) * 0.01;
  joint(0, 6) = joint(6, 0) = rho * 0.01;
  EXPECT_NEAR(JointCameraNees(truth, map, joint), 2.0 / (1.0 + rho), 1e-12);
  // Uncorrelated: the sum of the per-camera NEES.
  const MapMetrics m = ComputeMapMetrics(truth, map);
  EXPECT_NEAR(JointCameraNees(truth, map, Eigen::MatrixXd::Identity(12, 12) * 0.01),
              m.cameras[0].nees + m.cameras[1].nees, 1e-12);
  // Sizes that do not match the cameras, a camera without truth, a singular matrix: NaN.
  EXPECT_TRUE(std::isnan(JointCameraNees(truth, map, Eigen::MatrixXd::Identity(6, 6))));
  EXPECT_TRUE(std::isnan(JointCameraNees(truth, map, Eigen::MatrixXd::Zero(12, 12))));
  map.cameras[1].cam = 7;
  EXPECT_TRUE(std::isnan(JointCameraNees(truth, map, joint)));
}

TEST(CameraMetrics, EllipseAreaIsNinePiSqrtDetOfTheXyBlock) {
  const GroundTruth truth = MakeTruth();
  MapEstimate map = MakeEstimate(truth);
  // sigma_x = 0.2, sigma_y = 0.05, correlation 0.5: det = 0.04 * 0.0025 * (1 - 0.25).
  Mat6 P = Mat6::Identity();
  P(0, 0) = 0.04;
  P(1, 1) = 0.0025;
  P(0, 1) = P(1, 0) = 0.5 * 0.2 * 0.05;
  map.cameras[0].covariance = P;
  const MapMetrics m = ComputeMapMetrics(truth, map);
  const double expected = 9 * kPi * std::sqrt(0.04 * 0.0025 * 0.75);
  EXPECT_NEAR(m.cameras[0].ellipse_area_3sigma_m2, expected, 1e-15);
  // The other two have sigma 0.1 in x and y: 9 pi 0.01 each.
  EXPECT_NEAR(m.ellipse_area_3sigma_sum_m2, expected + 2 * 9 * kPi * 0.01, 1e-14);
  EXPECT_NEAR(m.cameras[0].position_std_m.x(), 0.2, 1e-15);
}

TEST(Nees, ErrorsDrawnFromTheCovarianceAverageTheDegreesOfFreedom) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n01;
  // Correlated, with rotation sigmas of about 0.1 rad: far from where Log wraps at pi.
  Mat6 A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = 0.05 * n01(rng);
  const Mat6 P = A * A.transpose() + 1e-3 * Mat6::Identity();
  const Eigen::LLT<Mat6> llt(P);
  const Mat6 L = llt.matrixL();
  const Pose3 truth = Pose3(Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(1.0, Vec3::UnitY()));
  double sum = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Vec6 w;
    for (int k = 0; k < 6; ++k) w[k] = n01(rng);
    const Pose3 est = BoxPlus(truth, L * w);
    sum += Nees(CameraPoseError(est, truth), P);
  }
  // The mean of n chi-square(6) values has standard deviation sqrt(12 / n) = 0.024.
  EXPECT_NEAR(sum / n, 6.0, 0.1);
  EXPECT_TRUE(std::isnan(Nees(Vec6::Ones(), Mat6::Zero())));
}

// The case the floor chart is for (eval/nees.h): a map turned about a far vertical axis by a
// Gaussian heading error, plus a small independent jitter, with the covariance a Laplace
// approximation would give (the first-order propagation, built here by hand at the estimate).
// Read in the floor chart the error is that Gaussian and the NEES averages 6; in the box-plus
// tangent the arc bends away from the straight ellipse and the NEES is inflated.
TEST(Nees, FloorChartIsConsistentForAMapTurnedAboutAFarPivot) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  GroundTruth truth = MakeTruth();
  truth.cameras.resize(1);
  const Pose3 T_true = truth.cameras[0].T_world_cam;
  const Vec3 pivot(-30.0, 2.0, 0.0);  // 30 m from the camera
  const double sigma_turn = 0.1;      // rad
  Vec6 jitter_sd;
  jitter_sd << 0.05, 0.05, 0.01, 0.002, 0.002, 0.002;
  double sum_floor = 0.0, sum_box_plus = 0.0, sum_floor_xy = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double a = sigma_turn * n01(rng);
    const Mat3 Rz = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
    Pose3 turned = Pose3::Identity();
    turned.linear() = Rz * T_true.linear();
    turned.translation() = Rz * (T_true.translation() - pivot) + pivot;
    Vec6 jitter;
    for (int k = 0; k < 6; ++k) jitter(k) = jitter_sd(k) * n01(rng);
    MapEstimate map = MakeEstimate(truth);
    map.cameras[0].T_world_cam = BoxPlus(turned, jitter);
    // d(estimate)/d(turn) at the estimate: the position swings about the pivot, the rotation
    // turns about z.
    Vec6 J;
    J.head<3>() = Vec3::UnitZ().cross(map.cameras[0].T_world_cam.translation() - pivot);
    J.tail<3>() = Vec3::UnitZ();
    map.cameras[0].covariance =
        sigma_turn * sigma_turn * J * J.transpose() + Mat6(jitter_sd.cwiseAbs2().asDiagonal());
    const MapMetrics m = ComputeMapMetrics(truth, map);
    sum_floor += m.cameras[0].nees_floor;
    sum_floor_xy += m.cameras[0].nees_floor_xy;
    sum_box_plus += m.cameras[0].nees;
    if (i == 0) {
      EXPECT_EQ(m.camera_nees_floor_mean, m.cameras[0].nees_floor);
      // One camera: the joint NEES in each chart is that camera's.
      EXPECT_NEAR(JointCameraNees(truth, map, map.cameras[0].covariance, PoseChart::kFloor),
                  m.cameras[0].nees_floor, 1e-9);
      EXPECT_NEAR(JointCameraNees(truth, map, map.cameras[0].covariance), m.cameras[0].nees, 1e-9);
    }
  }
  // Mean of n chi-square(6): standard deviation sqrt(12 / n) = 0.055.
  EXPECT_NEAR(sum_floor / n, 6.0, 0.25);
  EXPECT_NEAR(sum_floor_xy / n, 2.0, 0.15);
  EXPECT_GT(sum_box_plus / n, 7.0);
}

TEST(Evaluation, InnovationStatisticsAndJson) {
  std::vector<InnovationRecord> records(4);
  records[0].accepted = true;
  records[0].chi2 = 4.0;
  records[1].accepted = true;
  records[1].chi2 = 8.0;
  records[2].accepted = false;
  records[2].chi2 = 30.0;
  records[3].accepted = true;  // chi2 NaN: a back-end without innovations
  const InnovationStatistics s = ComputeInnovationStatistics(records);
  EXPECT_EQ(s.num_observations, 4);
  EXPECT_EQ(s.num_accepted, 3);
  EXPECT_EQ(s.num_rejected, 1);
  EXPECT_NEAR(s.mean_chi2, 14.0, 1e-15);
  EXPECT_NEAR(s.mean_chi2_accepted, 6.0, 1e-15);

  Dataset dataset;
  dataset.name = "hand-made";
  dataset.groundtruth = MakeTruth();
  MappingResults results;
  results.estimate = MakeEstimate(*dataset.groundtruth);
  results.estimate.source = "ekf";
  results.estimate.cameras.pop_back();
  results.dead_reckoning = MakeEstimate(*dataset.groundtruth);
  results.dead_reckoning->source = "dead_reckoning";
  results.innovations = records;
  const Evaluation e = Evaluate(dataset, results);
  const nlohmann::json j = nlohmann::json::parse(EvaluationJson(e));
  EXPECT_EQ(j["dataset"], "hand-made");
  EXPECT_EQ(j["estimate"]["source"], "ekf");
  EXPECT_EQ(j["estimate"]["num_cameras_mapped"], 2);
  EXPECT_EQ(j["estimate"]["unmapped_cameras"], nlohmann::json::array({2}));
  EXPECT_NEAR(j["estimate"]["robot_ate_m"].get<double>(), 0.0, 1e-15);
  EXPECT_TRUE(j["estimate"]["robot_max_jump_m"].is_number());  // the dataset has odometry: []
  EXPECT_EQ(j["dead_reckoning"]["source"], "dead_reckoning");
  EXPECT_NEAR(j["innovations"]["mean_chi2_accepted"].get<double>(), 6.0, 1e-15);
  EXPECT_EQ(j["estimate"]["cameras"][0]["error_box_minus"].size(), 6u);

  dataset.groundtruth.reset();
  EXPECT_THROW(Evaluate(dataset, results), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
