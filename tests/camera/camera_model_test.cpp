// Projection against OpenCV, analytic Jacobians against central differences and Ceres Jets,
// and the model's edge cases (behind the camera, validation, image bounds).

#include "camnet/camera/camera_model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "camera/random_camera.h"

namespace camnet {
namespace {

using testing::RandomCamera;
using testing::RandomPointInView;

cv::Mat ToCv(const Eigen::Matrix3d& K) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = K(r, c);
  return m;
}

cv::Mat ToCv(const DistortionVector& d) {
  cv::Mat m(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) m.at<double>(0, i) = d[i];
  return m;
}

// Frobenius norm of the difference over the norm of the reference, per column, so small
// columns (k3 near the centre) are checked as strictly as large ones (fx).
double WorstColumnRelativeError(const Eigen::MatrixXd& J, const Eigen::MatrixXd& J_ref) {
  double worst = 0.0;
  for (int c = 0; c < J.cols(); ++c) {
    const double ref = J_ref.col(c).norm();
    const double diff = (J.col(c) - J_ref.col(c)).norm();
    // Near the image centre the k3 column (fx·x·r⁶) all but vanishes; the floor keeps the ratio
    // finite there, far below any sensitivity a pixel measurement could resolve.
    worst = std::max(worst, diff / std::max(ref, 1e-4));
  }
  return worst;
}

TEST(CameraModelTest, ProjectMatchesOpenCvProjectPoints) {
  std::mt19937_64 rng(20240601);
  int compared = 0;
  double worst_px = 0.0;
  for (int c = 0; c < 20; ++c) {
    const CameraModel camera = RandomCamera(rng);
    std::vector<cv::Point3d> points;
    std::vector<Eigen::Vector2d> ours;
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector3d p_cam = RandomPointInView(camera, rng);
      Eigen::Vector2d uv;
      ASSERT_TRUE(camera.Project(p_cam, &uv));
      points.emplace_back(p_cam.x(), p_cam.y(), p_cam.z());
      ours.push_back(uv);
    }
    std::vector<cv::Point2d> reference;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), ToCv(camera.K()),
                      ToCv(camera.Distortion()), reference);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double err = (ours[i] - Eigen::Vector2d(reference[i].x, reference[i].y)).norm();
      worst_px = std::max(worst_px, err);
      ++compared;
    }
  }
  EXPECT_GE(compared, 1000);
  EXPECT_LE(worst_px, 1e-9);
}

TEST(CameraModelTest, TemplatedProjectEqualsDoubleProject) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const CameraModel camera = RandomCamera(rng);
    const Eigen::Vector3d p_cam = RandomPointInView(camera, rng);
    Eigen::Vector2d uv_member, uv_static;
    ASSERT_TRUE(camera.Project(p_cam, &uv_member));
    ASSERT_TRUE(CameraModel::Project(camera.params.data(), p_cam.data(), uv_static.data()));
    EXPECT_LE((uv_member - uv_static).norm(), 1e-12);
  }
}

TEST(CameraModelTest, AnalyticJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(11);
  double worst_point = 0.0, worst_params = 0.0;
  for (int i = 0; i < 300; ++i) {
    const CameraModel camera = RandomCamera(rng);
    const Eigen::Vector3d p_cam = RandomPointInView(camera, rng);
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> J_point;
    Eigen::Matrix<double, 2, kNumIntrinsics> J_params;
    ASSERT_TRUE(camera.Project(p_cam, &uv, &J_point, &J_params));

    Eigen::Matrix<double, 2, 3> J_point_num;
    const double h_point = 1e-5 * p_cam.z();
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d plus = p_cam, minus = p_cam;
      plus[k] += h_point;
      minus[k] -= h_point;
      Eigen::Vector2d uv_plus, uv_minus;
      ASSERT_TRUE(camera.Project(plus, &uv_plus));
      ASSERT_TRUE(camera.Project(minus, &uv_minus));
      J_point_num.col(k) = (uv_plus - uv_minus) / (2.0 * h_point);
    }
    Eigen::Matrix<double, 2, kNumIntrinsics> J_params_num;
    for (int k = 0; k < kNumIntrinsics; ++k) {
      CameraModel plus = camera, minus = camera;
      // uv is affine in each intrinsic on its own, so a central difference has no truncation
      // error at any step: a large step only shrinks the rounding error.
      const double h = 1e-2 * std::max(1.0, std::abs(camera.params[k]));
      plus.params[k] += h;
      minus.params[k] -= h;
      Eigen::Vector2d uv_plus, uv_minus;
      ASSERT_TRUE(plus.Project(p_cam, &uv_plus));
      ASSERT_TRUE(minus.Project(p_cam, &uv_minus));
      J_params_num.col(k) = (uv_plus - uv_minus) / (2.0 * h);
    }
    worst_point = std::max(worst_point, WorstColumnRelativeError(J_point, J_point_num));
    worst_params = std::max(worst_params, WorstColumnRelativeError(J_params, J_params_num));
  }
  EXPECT_LE(worst_point, 1e-6);
  EXPECT_LE(worst_params, 1e-6);
}

TEST(CameraModelTest, JetProjectGivesTheAnalyticJacobians) {
  using Jet = ceres::Jet<double, 3 + kNumIntrinsics>;
  std::mt19937_64 rng(13);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const CameraModel camera = RandomCamera(rng);
    const Eigen::Vector3d p_cam = RandomPointInView(camera, rng);
    Jet point[3], params[kNumIntrinsics], uv[2];
    for (int k = 0; k < 3; ++k) point[k] = Jet(p_cam[k], k);
    for (int k = 0; k < kNumIntrinsics; ++k) params[k] = Jet(camera.params[k], 3 + k);
    ASSERT_TRUE(CameraModel::Project(params, point, uv));

    Eigen::Vector2d uv_analytic;
    Eigen::Matrix<double, 2, 3> J_point;
    Eigen::Matrix<double, 2, kNumIntrinsics> J_params;
    ASSERT_TRUE(camera.Project(p_cam, &uv_analytic, &J_point, &J_params));
    Eigen::Matrix<double, 2, 3 + kNumIntrinsics> J_jet, J_ours;
    J_ours << J_point, J_params;
    for (int r = 0; r < 2; ++r) J_jet.row(r) = uv[r].v.transpose();
    EXPECT_LE(std::abs(uv[0].a - uv_analytic.x()), 1e-9);
    EXPECT_LE(std::abs(uv[1].a - uv_analytic.y()), 1e-9);
    worst = std::max(worst, WorstColumnRelativeError(J_ours, J_jet));
  }
  EXPECT_LE(worst, 1e-10);
}

TEST(CameraModelTest, PointsBehindOrOnThePlaneAreRejected) {
  std::mt19937_64 rng(17);
  const CameraModel camera = RandomCamera(rng);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector3d& p_cam :
       {Eigen::Vector3d(0.1, 0.2, 0.0), Eigen::Vector3d(0.1, 0.2, -1.0),
        Eigen::Vector3d(0.0, 0.0, -1e-12), Eigen::Vector3d(0.1, 0.2, nan)}) {
    const Eigen::Vector2d sentinel(-123.0, 456.0);
    Eigen::Vector2d uv = sentinel;
    Eigen::Matrix<double, 2, 3> J_point = Eigen::Matrix<double, 2, 3>::Constant(7.0);
    EXPECT_FALSE(camera.Project(p_cam, &uv, &J_point)) << p_cam.transpose();
    EXPECT_EQ(uv, sentinel);
    EXPECT_TRUE((J_point.array() == 7.0).all());
    Eigen::Vector2d uv_static = sentinel;
    EXPECT_FALSE(CameraModel::Project(camera.params.data(), p_cam.data(), uv_static.data()));
    EXPECT_EQ(uv_static, sentinel);
  }
}

TEST(CameraModelTest, KAndDistortionRoundTripThroughFromKD) {
  std::mt19937_64 rng(19);
  const CameraModel camera = RandomCamera(rng);
  const CameraModel rebuilt =
      CameraModel::FromKD(camera.width, camera.height, camera.K(), camera.Distortion());
  EXPECT_EQ(rebuilt.width, camera.width);
  EXPECT_EQ(rebuilt.height, camera.height);
  EXPECT_EQ(rebuilt.params, camera.params);
  EXPECT_EQ(camera.K()(0, 0), camera.fx());
  EXPECT_EQ(camera.K()(1, 2), camera.cy());
  EXPECT_EQ(camera.Distortion()[2], camera.params[kIndexP1]);

  Eigen::Matrix3d skewed = camera.K();
  skewed(0, 1) = 0.5;
  EXPECT_THROW(CameraModel::FromKD(640, 480, skewed, camera.Distortion()), std::invalid_argument);
  Eigen::Matrix3d bad_row = camera.K();
  bad_row(2, 2) = 2.0;
  EXPECT_THROW(CameraModel::FromKD(640, 480, bad_row, camera.Distortion()), std::invalid_argument);
}

// Expects Validate to throw std::invalid_argument whose message mentions `what`.
void ExpectInvalid(const CameraModel& camera, const std::string& what) {
  try {
    camera.Validate();
    ADD_FAILURE() << "Validate accepted a model with bad " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(CameraModelTest, ValidateRejectsBadModels) {
  std::mt19937_64 rng(23);
  const CameraModel good = RandomCamera(rng);
  EXPECT_NO_THROW(good.Validate());
  EXPECT_THROW(CameraModel().Validate(), std::invalid_argument);

  CameraModel bad = good;
  bad.width = 0;
  ExpectInvalid(bad, "image size");
  bad = good;
  bad.height = -480;
  ExpectInvalid(bad, "image size");
  bad = good;
  bad.params[kIndexFx] = 0.0;
  ExpectInvalid(bad, "fx");
  bad = good;
  bad.params[kIndexFy] = -800.0;
  ExpectInvalid(bad, "fy");
  bad = good;
  bad.params[kIndexK1] = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalid(bad, "k1");
  bad = good;
  bad.params[kIndexCx] = std::numeric_limits<double>::infinity();
  ExpectInvalid(bad, "cx");
}

TEST(CameraModelTest, InImageUsesOpenCvPixelCentres) {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  EXPECT_TRUE(camera.InImage({-0.5, -0.5}));
  EXPECT_TRUE(camera.InImage({639.5, 479.5}));
  EXPECT_TRUE(camera.InImage({320.0, 240.0}));
  EXPECT_FALSE(camera.InImage({-0.5001, 10.0}));
  EXPECT_FALSE(camera.InImage({10.0, 479.5001}));
  EXPECT_FALSE(camera.InImage({639.6, 10.0}));
  EXPECT_TRUE(camera.InImage({9.5, 9.5}, 10.0));
  EXPECT_FALSE(camera.InImage({9.4, 100.0}, 10.0));
  EXPECT_FALSE(camera.InImage({100.0, 469.6}, 10.0));
}

}  // namespace
}  // namespace camnet
