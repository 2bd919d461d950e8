// The EKF's propagate / update algebra against the textbook dense formulas, covariance
// invariants over long random sequences, gating of an injected outlier, cameras that look
// straight down, and the errors the filter raises for bad input.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "estimation/ekf_test_support.h"

namespace camnet {
namespace {

using ekf_testing::NoisyMeasurement;
using ekf_testing::RandomCovariance;
using ekf_testing::Uniform;

constexpr double kOneDegree = std::numbers::pi / 180.0;

Pose2 RandomIncrement(std::mt19937_64& rng) {
  return Pose2{Uniform(rng, -0.2, 0.5), Uniform(rng, -0.1, 0.1), Uniform(rng, -0.4, 0.4)};
}

// A camera 1.5-3.5 m from the robot, 1.5-3 m up, looking at it (pitch well inside +-90 deg).
Vec6 RandomCameraNear(const Pose2& robot, std::mt19937_64& rng) {
  const double bearing = Uniform(rng, -std::numbers::pi, std::numbers::pi);
  const double range = Uniform(rng, 1.5, 3.5);
  const Vec3 p(robot.x + range * std::cos(bearing), robot.y + range * std::sin(bearing),
               Uniform(rng, 1.5, 3.0));
  return ekf_testing::CameraLookingAt(p, Vec3(robot.x, robot.y, 0.5));
}

Mat6 RandomMeasurementCovariance(std::mt19937_64& rng) {
  // Translation sigmas of a few mm to cm, rotation a few mrad, with correlations.
  Mat6 C = RandomCovariance<6>(rng, 0.003, 0.02);
  C.bottomRightCorner<3, 3>() *= 0.25;
  C.topRightCorner<3, 3>() *= 0.5;
  C.bottomLeftCorner<3, 3>() *= 0.5;
  return C;
}

// A filter with `num_cameras` cameras built by random propagations, augmentations and
// updates, so that P is dense and every block is correlated with every other.
Ekf RandomFilter(int num_cameras, std::mt19937_64& rng, const EkfOptions& options) {
  Ekf ekf(ekf_testing::RandomPose2(rng, 2.0), RandomCovariance<3>(rng, 0.01, 0.05), 0, options);
  std::int64_t t_ns = 0;
  for (int cam = 0; cam < num_cameras; ++cam) {
    for (int step = 0; step < 3; ++step) {
      t_ns += 100'000'000;
      ekf.Propagate(t_ns, RandomIncrement(rng), RandomCovariance<3>(rng, 0.005, 0.02));
    }
    const Vec6 camera = RandomCameraNear(ekf.RobotPose(), rng);
    ekf.AugmentCamera(NoisyMeasurement(cam, FromXyzRpy(camera), ekf.RobotPose(),
                                       RandomMeasurementCovariance(rng), rng));
    if (cam > 0) {
      const int seen = std::uniform_int_distribution<int>(0, cam - 1)(rng);
      ekf.Update(NoisyMeasurement(seen, ekf.CameraPose(seen), ekf.RobotPose(),
                                  RandomMeasurementCovariance(rng), rng));
    }
  }
  return ekf;
}

double MinEigenvalue(const Eigen::MatrixXd& P) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

Eigen::VectorXd StateVector(const EkfState& state) {
  Eigen::VectorXd x(state.Dim());
  x.head<3>() = ToVector(state.Robot());
  for (const EkfCamera& camera : state.Cameras()) x.segment<6>(camera.offset) = camera.xyz_rpy;
  return x;
}

// The filter's linearization point for one camera's measurement Jacobian.
RelativePoseJacobians FilterJacobians(const Ekf& ekf, const EkfCamera& camera) {
  return ekf.options().first_estimate_jacobians
             ? PredictRelativePoseJacobians(ekf.State().RobotFirstEstimate(),
                                            camera.xyz_rpy_first_estimate)
             : PredictRelativePoseJacobians(ekf.State().Robot(), camera.xyz_rpy);
}

class EkfUpdateAlgebraTest : public ::testing::TestWithParam<bool> {
 protected:
  EkfOptions Options() const {
    EkfOptions options;
    options.first_estimate_jacobians = GetParam();
    return options;
  }
};

TEST_P(EkfUpdateAlgebraTest, FastUpdateEqualsDenseJosephUpdate) {
  std::mt19937_64 rng(1001);
  EkfOptions options = Options();
  options.gate_chi2 = std::numeric_limits<double>::infinity();
  Ekf ekf = RandomFilter(20, rng, options);
  ASSERT_EQ(ekf.State().Dim(), 3 + 6 * 20);

  double worst_P = 0.0;
  double worst_x = 0.0;
  for (int cam : {0, 7, 19, 3, 19}) {
    const EkfState& state = ekf.State();
    const int n = state.Dim();
    const Eigen::MatrixXd P = state.Covariance();
    const Eigen::VectorXd x = StateVector(state);
    const EkfCamera camera = state.Camera(cam);

    // A measurement some way from the prediction, so the correction is not tiny.
    const Mat6 C = RandomMeasurementCovariance(rng);
    RelativePoseMeasurement z =
        NoisyMeasurement(cam, FromXyzRpy(camera.xyz_rpy), state.Robot(), 9.0 * C, rng);
    z.covariance = C;

    // Textbook dense EKF update with the same model and linearization point.
    const RelativePoseJacobians J = FilterJacobians(ekf, camera);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6, n);
    H.leftCols<3>() = J.robot;
    H.middleCols<6>(camera.offset) = J.camera;
    const Eigen::MatrixXd S = H * P * H.transpose() + C;
    const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
    const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(n, n) - K * H;
    const Eigen::MatrixXd P_expected = I_KH * P * I_KH.transpose() + K * C * K.transpose();
    const Vec6 r = BoxMinus(z.T_cam_robot, PredictRelativePose(state.Robot(), camera.xyz_rpy));
    const Eigen::VectorXd x_expected = x + K * r;

    const ObservationResult result = ekf.Update(z);
    ASSERT_TRUE(result.accepted);
    EXPECT_NEAR(result.chi2, r.dot(S.ldlt().solve(r)), 1e-9 * result.chi2);
    EXPECT_LT((result.innovation - r).norm(), 1e-15);

    const Eigen::MatrixXd P_after = ekf.State().Covariance();
    const double scale = P.cwiseAbs().maxCoeff();
    worst_P = std::max(worst_P, (P_after - P_expected).cwiseAbs().maxCoeff() / scale);
    Eigen::VectorXd dx = StateVector(ekf.State()) - x_expected;
    for (const EkfCamera& c : ekf.State().Cameras()) {
      for (int i = 3; i < 6; ++i) dx[c.offset + i] = WrapAngle(dx[c.offset + i]);
    }
    dx[2] = WrapAngle(dx[2]);
    worst_x = std::max(worst_x, dx.cwiseAbs().maxCoeff());
  }
  std::cout << std::scientific
            << "fast vs dense Joseph on 20 cameras: max |dP| / max |P| = " << worst_P
            << ", max |dx| = " << worst_x << std::defaultfloat << "\n";
  EXPECT_LT(worst_P, 1e-10);
  EXPECT_LT(worst_x, 1e-10);
}

TEST_P(EkfUpdateAlgebraTest, PropagationEqualsDenseJacobianPropagation) {
  std::mt19937_64 rng(1002);
  Ekf ekf = RandomFilter(5, rng, Options());  // ends with an update: estimate != first estimate
  const int n = ekf.State().Dim();
  const Eigen::MatrixXd P = ekf.State().Covariance();
  const Pose2 robot = ekf.RobotPose();
  const Pose2 first_estimate = ekf.State().RobotFirstEstimate();
  ASSERT_GT(std::abs(robot.x - first_estimate.x), 1e-6);
  const Pose2 u = RandomIncrement(rng);
  const Mat3 Q = RandomCovariance<3>(rng, 0.01, 0.03);
  const Pose2 expected = Compose(robot, u);

  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(n, n);
  F.topLeftCorner<3, 3>() = ComposeJacobianLeft(robot, u);
  if (GetParam()) {
    // First-estimate Jacobian: the heading column uses the step between the propagated
    // estimates, J (p_{k+1|k} - p_{k|k-1}).
    F(0, 2) = -(expected.y - first_estimate.y);
    F(1, 2) = expected.x - first_estimate.x;
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, 3);
  G.topRows<3>() = ComposeJacobianRight(robot, u);
  const Eigen::MatrixXd P_expected = F * P * F.transpose() + G * Q * G.transpose();

  ekf.Propagate(ekf.TimeNs() + 1, u, Q);
  EXPECT_NEAR(ekf.RobotPose().x, expected.x, 1e-15);
  EXPECT_NEAR(ekf.RobotPose().y, expected.y, 1e-15);
  EXPECT_NEAR(ekf.RobotPose().theta, expected.theta, 1e-15);
  EXPECT_EQ(ekf.State().RobotFirstEstimate().x, ekf.RobotPose().x);
  EXPECT_LT((ekf.State().Covariance() - P_expected).cwiseAbs().maxCoeff(), 1e-14);
}

INSTANTIATE_TEST_SUITE_P(Linearization, EkfUpdateAlgebraTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "FirstEstimateJacobians" : "LatestEstimate";
                         });

TEST(EkfUpdateTest, CovarianceStaysSymmetricPositiveDefinite) {
  std::mt19937_64 rng(1003);
  Ekf ekf = RandomFilter(8, rng, EkfOptions());
  double min_eigenvalue = std::numeric_limits<double>::infinity();
  for (int step = 0; step < 300; ++step) {
    ekf.Propagate(ekf.TimeNs() + 1, RandomIncrement(rng), RandomCovariance<3>(rng, 0.002, 0.01));
    const int cam = std::uniform_int_distribution<int>(0, 7)(rng);
    ekf.Update(NoisyMeasurement(cam, ekf.CameraPose(cam), ekf.RobotPose(),
                                RandomMeasurementCovariance(rng), rng));
    const Eigen::MatrixXd P = ekf.State().Covariance();
    ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0) << "step " << step;
    min_eigenvalue = std::min(min_eigenvalue, MinEigenvalue(P));
    ASSERT_GT(min_eigenvalue, 0.0) << "step " << step;
  }
  std::cout << std::scientific << "smallest eigenvalue of P over 300 steps: " << min_eigenvalue
            << std::defaultfloat << "\n";
}

TEST(EkfUpdateTest, GatingRejectsOutlierAndAcceptsTrueDetection) {
  std::mt19937_64 rng(1004);
  const Pose2 robot_true{1.0, 2.0, 0.4};
  Vec6 camera_true;
  camera_true << 3.0, 2.5, 2.2, 0.0, 0.0, 0.0;
  camera_true = ekf_testing::CameraLookingAt(camera_true.head<3>(), Vec3(1.0, 2.0, 0.5));
  const Mat6 C = RandomMeasurementCovariance(rng);

  Ekf ekf(robot_true, Mat3::Zero(), 0);
  ekf.AugmentCamera(NoisyMeasurement(4, FromXyzRpy(camera_true), robot_true, C, rng));
  ekf.Propagate(1, Pose2{0.1, 0.0, 0.0}, Eigen::Vector3d(1e-4, 1e-5, 1e-4).asDiagonal());
  const Pose2 robot_now = Compose(robot_true, Pose2{0.1, 0.0, 0.0});

  // An outlier: the true relative pose shifted by 0.5 m along the camera's x axis.
  RelativePoseMeasurement outlier = NoisyMeasurement(4, FromXyzRpy(camera_true), robot_now, C, rng);
  outlier.T_cam_robot.translation() += Vec3(0.5, 0.0, 0.0);
  const Eigen::MatrixXd P_before = ekf.State().Covariance();
  const Pose2 robot_before = ekf.RobotPose();
  const ObservationResult rejected = ekf.Update(outlier);
  EXPECT_FALSE(rejected.accepted);
  EXPECT_GT(rejected.chi2, ekf.options().gate_chi2);
  EXPECT_NEAR(rejected.whitened_innovation.squaredNorm(), rejected.chi2, 1e-9 * rejected.chi2);
  EXPECT_EQ(ekf.NumRejected(), 1);
  EXPECT_EQ(ekf.NumAccepted(), 0);
  EXPECT_EQ(ekf.State().Covariance(), P_before);
  EXPECT_EQ(ekf.RobotPose().x, robot_before.x);

  const ObservationResult accepted =
      ekf.Update(NoisyMeasurement(4, FromXyzRpy(camera_true), robot_now, C, rng));
  EXPECT_TRUE(accepted.accepted);
  EXPECT_LT(accepted.chi2, ekf.options().gate_chi2);
  EXPECT_EQ(ekf.NumAccepted(), 1);
  std::cout << "gating: outlier chi2 " << rejected.chi2 << " (rejected), true detection chi2 "
            << accepted.chi2 << " (accepted), gate " << ekf.options().gate_chi2 << "\n";
}

// A camera whose true pitch is within 1e-4 deg of vertical: its estimated pitch crosses
// +-90 deg back and forth (by ~0.06 deg, its standard deviation); the SO(3) innovation and the
// chart switch keep the estimate right.
TEST(EkfUpdateTest, CameraLookingStraightDownOrUpStaysConsistent) {
  for (double pitch_deg : {89.9999, -89.9999}) {
    std::mt19937_64 rng(1005);
    Vec6 camera_true;
    camera_true << 1.0, 0.5, 2.5, 0.3, pitch_deg * kOneDegree, -1.2;
    const Pose3 T_world_cam = FromXyzRpy(camera_true);
    Mat6 C = Mat6::Zero();
    C.diagonal() << 4e-6, 4e-6, 1e-5, 1e-6, 1e-6, 1e-6;

    Pose2 robot_true{1.1, 0.4, 0.2};
    Ekf ekf(robot_true, Mat3::Zero(), 0);
    ekf.AugmentCamera(NoisyMeasurement(2, T_world_cam, robot_true, C, rng));
    for (int step = 1; step <= 100; ++step) {
      const Pose2 u{0.01, 0.0, 0.05};
      const Mat3 Q = Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal();
      robot_true =
          Compose(robot_true, Pose2{u.x + std::sqrt(Q(0, 0)) * ekf_testing::Normal<1>(rng)[0],
                                    u.y + std::sqrt(Q(1, 1)) * ekf_testing::Normal<1>(rng)[0],
                                    u.theta + std::sqrt(Q(2, 2)) * ekf_testing::Normal<1>(rng)[0]});
      ekf.Propagate(step, u, Q);
      const ObservationResult result =
          ekf.Update(NoisyMeasurement(2, T_world_cam, robot_true, C, rng));
      ASSERT_TRUE(result.innovation.allFinite());
      const double pitch = ekf.State().Camera(2).xyz_rpy[4];
      ASSERT_LE(std::abs(pitch), 0.5 * std::numbers::pi);
    }
    const Vec6 error = BoxMinus(T_world_cam, ekf.CameraPose(2));
    const Mat6 Sigma = ekf.CameraCovariance(2);
    const double nees = error.dot(Sigma.ldlt().solve(error));
    std::cout << std::setprecision(7) << "pitch " << pitch_deg << std::setprecision(3)
              << " deg: rotation error " << error.tail<3>().norm() << " rad, translation error "
              << error.head<3>().norm() << " m, NEES " << nees << ", accepted " << ekf.NumAccepted()
              << "/100\n"
              << std::setprecision(6);
    EXPECT_LT(error.tail<3>().norm(), 1e-3);
    EXPECT_LT(error.head<3>().norm(), 5e-3);
    EXPECT_LT(nees, ekf_testing::Chi2Quantile(0.9999, 6.0));
    EXPECT_GE(ekf.NumAccepted(), 95);
  }
}

// An update that carries a camera's pitch past +90 deg: the filter switches the camera to the
// equivalent angles (roll + pi, pi - pitch, yaw + pi) and negates the pitch row and column of P.
// The rotation and the box-plus covariance must be those of the dense update in the old angles.
TEST(EkfUpdateTest, PitchPastVerticalSwitchesAnglesAndKeepsCovariance) {
  for (bool first_estimate_jacobians : {true, false}) {
    std::mt19937_64 rng(1009);
    EkfOptions options;
    options.first_estimate_jacobians = first_estimate_jacobians;
    const Pose2 robot{0.2, -0.1, 0.4};
    Vec6 camera;
    camera << 0.3, 0.0, 2.5, 0.4, 89.9 * kOneDegree, -0.7;
    Mat6 C_augment = Mat6::Zero();
    C_augment.diagonal() << 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4;
    Ekf ekf(robot, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal(), 0, options);
    RelativePoseMeasurement first;
    first.cam = 5;
    first.T_cam_robot = PredictRelativePose(robot, camera);
    first.covariance = C_augment;
    ekf.AugmentCamera(first);

    // The camera is really pitched 90.2 deg (written with those angles): a precise detection
    // pulls the estimate past vertical.
    Vec6 camera_true = camera;
    camera_true[4] = 90.2 * kOneDegree;
    RelativePoseMeasurement z;
    z.cam = 5;
    z.T_cam_robot = PredictRelativePose(robot, camera_true);
    z.covariance = 1e-4 * C_augment;

    const EkfState& state = ekf.State();
    const EkfCamera before = state.Camera(5);
    const Eigen::MatrixXd P = state.Covariance();
    const RelativePoseJacobians J = FilterJacobians(ekf, before);
    Eigen::Matrix<double, 6, 9> H;
    H << J.robot, J.camera;
    const Mat6 S = H * P * H.transpose() + z.covariance;
    const Eigen::Matrix<double, 9, 6> K = P * H.transpose() * S.inverse();
    const Eigen::Matrix<double, 9, 9> I_KH = Eigen::Matrix<double, 9, 9>::Identity() - K * H;
    const Eigen::Matrix<double, 9, 9> P_expected =
        I_KH * P * I_KH.transpose() + K * z.covariance * K.transpose();
    const Vec6 r = BoxMinus(z.T_cam_robot, PredictRelativePose(state.Robot(), before.xyz_rpy));
    const Vec6 camera_expected = before.xyz_rpy + (K * r).tail<6>();
    ASSERT_GT(camera_expected[4], 0.5 * std::numbers::pi);  // the dense update leaves the range

    ASSERT_TRUE(ekf.Update(z).accepted);
    const EkfCamera& after = ekf.State().Camera(5);
    EXPECT_LE(after.xyz_rpy[4], 0.5 * std::numbers::pi);
    EXPECT_LT(BoxMinus(FromXyzRpy(after.xyz_rpy), FromXyzRpy(camera_expected)).norm(), 1e-12);
    EXPECT_LT(BoxMinus(FromXyzRpy(after.xyz_rpy), FromXyzRpy(camera_true)).norm(), 1e-3);

    Eigen::Matrix<double, 9, 9> T = Eigen::Matrix<double, 9, 9>::Identity();
    T.bottomRightCorner<6, 6>() = XyzRpyToTangent(camera_expected);
    const Eigen::Matrix<double, 9, 9> joint_expected = T * P_expected * T.transpose();
    const Eigen::Matrix<double, 9, 9> joint = ekf.RobotCameraCovariance(5);
    EXPECT_LT((joint - joint_expected).cwiseAbs().maxCoeff(),
              1e-9 * joint_expected.cwiseAbs().maxCoeff())
        << "filter\n"
        << joint << "\nexpected\n"
        << joint_expected;
  }
}

TEST(EkfUpdateTest, EstimatorInterfaceReportsTangentCovariances) {
  std::mt19937_64 rng(1006);
  Ekf ekf = RandomFilter(4, rng, EkfOptions());
  const Estimator& estimator = ekf;
  ASSERT_EQ(estimator.Cameras(), (std::vector<int>{0, 1, 2, 3}));
  for (int cam : estimator.Cameras()) {
    const EkfCamera& camera = ekf.State().Camera(cam);
    const Mat6 T = XyzRpyToTangent(camera.xyz_rpy);
    const Mat6 expected = T * ekf.State().CameraCovarianceXyzRpy(cam) * T.transpose();
    EXPECT_LT((estimator.CameraCovariance(cam) - expected).cwiseAbs().maxCoeff(), 1e-15);
    const Eigen::Matrix<double, 9, 9> joint = estimator.RobotCameraCovariance(cam);
    EXPECT_LT((joint.topLeftCorner<3, 3>() - estimator.RobotCovariance()).norm(), 1e-15);
    EXPECT_LT((joint.bottomRightCorner<6, 6>() - estimator.CameraCovariance(cam)).norm(), 1e-15);
    const Eigen::MatrixXd P = ekf.State().Covariance();
    EXPECT_LT(
        (joint.topRightCorner<3, 6>() - P.block<3, 6>(0, camera.offset) * T.transpose()).norm(),
        1e-15);
    EXPECT_LT(BoxMinus(estimator.CameraPose(cam), FromXyzRpy(camera.xyz_rpy)).norm(), 1e-15);
  }
  EXPECT_TRUE(estimator.HasCamera(3));
  EXPECT_FALSE(estimator.HasCamera(4));

  // Several cameras at once, in the order asked for: T_a P_ab T_b^T, and the diagonal blocks
  // are CameraCovariance.
  const std::vector<int> order = {2, 0, 3};
  const Eigen::MatrixXd all = estimator.CamerasCovariance(order);
  ASSERT_EQ(all.rows(), 18);
  ASSERT_EQ(all.cols(), 18);
  const Eigen::MatrixXd P = ekf.State().Covariance();
  for (int a = 0; a < 3; ++a) {
    const EkfCamera& ca = ekf.State().Camera(order[a]);
    EXPECT_LT((all.block<6, 6>(6 * a, 6 * a) - estimator.CameraCovariance(order[a])).norm(),
              1e-12 * all.norm());
    for (int b = 0; b < 3; ++b) {
      const EkfCamera& cb = ekf.State().Camera(order[b]);
      const Mat6 expected = XyzRpyToTangent(ca.xyz_rpy) * P.block<6, 6>(ca.offset, cb.offset) *
                            XyzRpyToTangent(cb.xyz_rpy).transpose();
      EXPECT_LT((all.block<6, 6>(6 * a, 6 * b) - expected).norm(), 1e-12 * all.norm())
          << order[a] << ", " << order[b];
    }
  }
  EXPECT_GT((all.block<6, 6>(0, 6).norm()), 1e-6 * all.norm());  // cross terms present
  EXPECT_THROW(estimator.CamerasCovariance({0, 4}), std::invalid_argument);

  // The robot and several cameras at once (the seam's default assembly): the robot rows are
  // P's robot rows, the camera rows T P Tᵀ as above.
  const Eigen::MatrixXd robot_cams = estimator.RobotCamerasCovariance(order);
  ASSERT_EQ(robot_cams.rows(), 21);
  EXPECT_LT((robot_cams.topLeftCorner<3, 3>() - P.topLeftCorner<3, 3>()).norm(), 1e-12);
  EXPECT_LT((robot_cams.bottomRightCorner(18, 18) - all).norm(), 1e-12 * all.norm());
  for (int a = 0; a < 3; ++a) {
    const EkfCamera& ca = ekf.State().Camera(order[a]);
    const Eigen::Matrix<double, 3, 6> expected =
        P.block<3, 6>(0, ca.offset) * XyzRpyToTangent(ca.xyz_rpy).transpose();
    EXPECT_LT((robot_cams.block<3, 6>(0, 3 + 6 * a) - expected).norm(), 1e-12 * all.norm());
    EXPECT_LT((robot_cams.block<6, 3>(3 + 6 * a, 0) - expected.transpose()).norm(),
              1e-12 * all.norm());
  }
  EXPECT_THROW(estimator.RobotCamerasCovariance({0, 4}), std::invalid_argument);
}

TEST(EkfUpdateTest, ObserveAndAddCameraGoThroughTheSeam) {
  std::mt19937_64 rng(1007);
  const Pose2 robot{0.0, 0.0, 0.0};
  const Vec6 camera = ekf_testing::CameraLookingAt(Vec3(2.0, 0.0, 2.0), Vec3(0.0, 0.0, 0.5));
  const Mat6 C = RandomMeasurementCovariance(rng);
  Ekf ekf(robot, Mat3::Zero(), 0);
  Estimator& estimator = ekf;
  Observation first{NoisyMeasurement(9, FromXyzRpy(camera), robot, C, rng), nullptr};
  estimator.AddCamera(first, nullptr);
  EXPECT_TRUE(estimator.HasCamera(9));
  const ObservationResult result =
      estimator.Observe({NoisyMeasurement(9, FromXyzRpy(camera), robot, C, rng), nullptr});
  EXPECT_EQ(result.cam, 9);
  EXPECT_TRUE(result.accepted);
  EXPECT_EQ(ekf.NumAccepted(), 1);
}

// EkfOptions::iterated_mean. Camera 0 is placed from an exactly known robot; camera 1 from
// the robot after a drive that left it 0.6 rad unsure of its heading (it is 0.7 rad off). Back
// at camera 0 the robot is relocalized, and camera 1's estimate moves with it, far from the
// first estimate its Jacobian is taken at. Seen by camera 1 again, one linear step at that
// first estimate falls short of the measurement; the iterated mean is the minimum of the
// update's cost J(x) = |z [-] h(x)|^2 / Cw + |x - x0|^2 / P0: well below the one-step mean's
// cost, and no step of 1e-4 along any coordinate lowers it.
TEST(EkfUpdateTest, IteratedMeanMinimizesTheUpdatesCost) {
  std::mt19937_64 rng(1010);
  const Mat6 C = RandomMeasurementCovariance(rng);
  const Vec6 camera0 = ekf_testing::CameraLookingAt(Vec3(2.0, -2.0, 2.2), Vec3(0.0, 0.0, 0.5));
  const Vec6 camera1 = ekf_testing::CameraLookingAt(Vec3(6.0, 0.5, 2.2), Vec3(0.0, 0.0, 0.5));
  auto seen = [&](int cam, const Vec6& camera, const Pose2& robot, std::int64_t t_ns) {
    RelativePoseMeasurement z;
    z.cam = cam;
    z.t_ns = t_ns;
    z.T_cam_robot = FromXyzRpy(camera).inverse() * Lift(robot);
    z.covariance = C;
    return z;
  };
  // The odometry reports no motion; the robot is where the measurements say (0.7 rad and a
  // metre from the estimate from camera 1's placement on).
  const Pose2 still{0.0, 0.0, 0.0};
  const RelativePoseMeasurement last = seen(1, camera1, Pose2{0.9, -0.4, 0.75}, 3);
  auto filter = [&](bool iterated) {
    EkfOptions options;
    options.iterated_mean = iterated;
    options.gate_chi2 = std::numeric_limits<double>::infinity();
    Ekf ekf(still, Mat3::Zero(), 0, options);
    ekf.AugmentCamera(seen(0, camera0, still, 0));
    ekf.Propagate(1, still, Eigen::Vector3d(0.09, 0.09, 0.36).asDiagonal());
    ekf.AugmentCamera(seen(1, camera1, Pose2{0.8, -0.5, 0.7}, 1));
    ekf.Propagate(2, still, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal());
    ekf.Update(seen(0, camera0, Pose2{0.8, -0.5, 0.7}, 2));
    ekf.Propagate(3, still, Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal());
    return ekf;
  };
  auto state = [](const Ekf& ekf) {
    Eigen::VectorXd x(15);
    const Pose2 r = ekf.RobotPose();
    x << r.x, r.y, r.theta, ekf.State().Camera(0).xyz_rpy, ekf.State().Camera(1).xyz_rpy;
    return x;
  };
  const Eigen::LLT<Mat6> noise(C);
  // The cost of the last update, about the filter's state and covariance before it.
  auto cost_about = [&](const Ekf& before) {
    const Eigen::VectorXd x0 = state(before);
    const Eigen::MatrixXd P0 = before.State().Covariance();
    return [x0, P0, &noise, &last](const Eigen::VectorXd& x) {
      const Vec6 r =
          BoxMinus(last.T_cam_robot, PredictRelativePose(Pose2{x[0], x[1], x[2]}, x.segment<6>(9)));
      return r.dot(noise.solve(r)) + (x - x0).dot(Eigen::LLT<Eigen::MatrixXd>(P0).solve(x - x0));
    };
  };
  Ekf plain = filter(false);
  Ekf iterated = filter(true);
  ASSERT_EQ(plain.State().Covariance().rows(), 15);
  const Vec6 moved =
      plain.State().Camera(1).xyz_rpy - plain.State().Camera(1).xyz_rpy_first_estimate;
  std::cout << "camera 1 moved from its first estimate by " << moved.head<3>().norm() << " m, "
            << std::abs(moved[5]) << " rad in yaw\n";
  const auto plain_cost = cost_about(plain);
  const auto iterated_cost = cost_about(iterated);
  plain.Update(last);
  iterated.Update(last);
  const double j_plain = plain_cost(state(plain));
  const double j_iterated = iterated_cost(state(iterated));
  std::cout << "update cost: one step " << j_plain << ", iterated " << j_iterated << "\n";
  EXPECT_LT(j_iterated, 0.5 * j_plain);
  for (int k = 0; k < 15; ++k) {
    for (double step : {-1e-4, 1e-4}) {
      Eigen::VectorXd x = state(iterated);
      x[k] += step;
      EXPECT_GE(iterated_cost(x), j_iterated - 1e-9 * j_iterated)
          << "coordinate " << k << ", " << step;
    }
  }
  // The covariance update is the first-estimate one in both: the two differ only through the
  // linearization points the earlier, different means gave the propagation.
  const Eigen::MatrixXd dP = iterated.State().Covariance() - plain.State().Covariance();
  const double relative =
      dP.cwiseAbs().maxCoeff() / plain.State().Covariance().cwiseAbs().maxCoeff();
  std::cout << "covariances after it: largest difference " << relative << " of the largest entry\n";
  EXPECT_LT(relative, 0.05);
}

TEST(EkfUpdateTest, BadInputThrowsWithContext) {
  std::mt19937_64 rng(1008);
  const Pose2 robot{0.0, 0.0, 0.0};
  const Vec6 camera = ekf_testing::CameraLookingAt(Vec3(2.0, 0.0, 2.0), Vec3(0.0, 0.0, 0.5));
  const Mat6 C = RandomMeasurementCovariance(rng);
  Ekf ekf(robot, Mat3::Zero(), 10);
  const RelativePoseMeasurement z = NoisyMeasurement(1, FromXyzRpy(camera), robot, C, rng);

  EXPECT_THROW(ekf.Update(z), std::invalid_argument);  // camera not mapped yet
  ekf.AugmentCamera(z);
  EXPECT_THROW(ekf.AugmentCamera(z), std::invalid_argument);  // mapped twice

  RelativePoseMeasurement asymmetric = z;
  asymmetric.covariance(0, 1) += 1e-3;
  EXPECT_THROW(ekf.Update(asymmetric), std::invalid_argument);
  RelativePoseMeasurement indefinite = z;
  indefinite.covariance(2, 2) = -1e-3;
  EXPECT_THROW(ekf.Update(indefinite), std::invalid_argument);

  EXPECT_THROW(ekf.Propagate(9, Pose2{}, Mat3::Zero()), std::invalid_argument);  // backwards
  EXPECT_THROW(ekf.Propagate(11, Pose2{std::nan(""), 0.0, 0.0}, Mat3::Zero()),
               std::invalid_argument);

  // A camera exactly above the robot looking straight down cannot be held in roll-pitch-yaw.
  Vec6 vertical;
  vertical << 0.0, 0.0, 2.5, 0.0, 0.5 * std::numbers::pi, 0.0;
  RelativePoseMeasurement straight_down = z;
  straight_down.cam = 2;
  straight_down.T_cam_robot = PredictRelativePose(robot, vertical);
  try {
    ekf.AugmentCamera(straight_down);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("camera 2"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(ekf.HasCamera(2));

  EkfOptions options;
  options.gate_chi2 = 0.0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  EXPECT_THROW(Ekf(robot, Mat3::Zero(), 0, options), std::invalid_argument);
  options = EkfOptions();
  options.min_cos_pitch = std::nan("");
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  EXPECT_NO_THROW(EkfOptions().Validate());
}

}  // namespace
}  // namespace camnet
