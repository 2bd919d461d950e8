// The calibrator against published results on public data: OpenCV's sample chessboard photos
// (left*.jpg) and OpenCV's own numeric regression set calib1.dat with the Bouguet toolbox's
// reference solution. Both from ../shared/data/opencv_calib (see its README).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "camnet/calib/camera_calibrator.h"
#include "camnet/calib/chessboard.h"
#include "test_support.h"

namespace camnet {
namespace {

TEST(OpenCvReferenceTest, SampleChessboardPhotosMatchThePublishedCalibration) {
  CAMNET_REQUIRE_SHARED_DATA("opencv_calib");
  const std::filesystem::path dir = shared_data_dir / "opencv_calib";
  // The 13 images of the upstream list (there is no left10), 9x6 inner corners.
  const std::vector<std::string> names = {"left01", "left02", "left03", "left04", "left05",
                                          "left06", "left07", "left08", "left09", "left11",
                                          "left12", "left13", "left14"};
  CalibrationData data;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const ChessboardDetection board = DetectChessboard(dir / (names[i] + ".jpg"), 9, 6);
    ASSERT_TRUE(board.found) << names[i];
    data.width = board.width;
    data.height = board.height;
    data.images.push_back(MakeChessboardCalibrationImage(board.corners, 9, 6, 1.0, i));
  }

  // The published run (samples/python/calibrate.py): free aspect ratio, 5 coefficients, plain
  // least squares.
  CalibrationOptions options;
  options.free_distortion = {true, true, true, true, true};
  options.huber_scale_px = 0.0;
  const CalibrationResult result = CalibrateCamera(data, options);
  ASSERT_TRUE(result.ok()) << result.message;
  std::cout << "left*.jpg: fx " << result.camera.fx() << " fy " << result.camera.fy() << " cx "
            << result.camera.cx() << " cy " << result.camera.cy() << " dist "
            << result.camera.Distortion().transpose() << " RMS " << result.rms_px << " px; std "
            << result.param_std.transpose() << "\n";

  EXPECT_NEAR(result.camera.fx(), 532.85, 0.005 * 532.85);
  EXPECT_NEAR(result.camera.fy(), 532.85, 0.005 * 532.85);
  EXPECT_NEAR(result.camera.cx(), 342.5, 2.0);
  EXPECT_NEAR(result.camera.cy(), 233.9, 2.0);
  EXPECT_LE(result.rms_px, 0.21);
  EXPECT_EQ(result.images.size(), names.size());
}

// calib1.dat, parsed as OpenCV's test_cameracalibration.cpp reads it.
struct Calib1Data {
  int width = 0, height = 0, board_w = 0, board_h = 0, num_images = 0, flags = 0;
  std::vector<std::vector<Eigen::Vector3d>> object;
  std::vector<std::vector<Eigen::Vector2d>> image;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Vector4d k1k2p1p2;
  std::vector<Eigen::Matrix3d> R_cam_board;
  std::vector<Eigen::Vector3d> t_cam_board;
};

Calib1Data ReadCalib1(const std::filesystem::path& file) {
  std::ifstream in(file);
  Calib1Data d;
  int fixed_point = 0;
  in >> d.width >> d.height >> d.board_w >> d.board_h >> d.num_images >> d.flags >> fixed_point;
  const int n = d.board_w * d.board_h;
  d.object.resize(d.num_images);
  d.image.resize(d.num_images);
  for (auto& points : d.object) {
    points.resize(n);
    for (auto& p : points) in >> p.x() >> p.y() >> p.z();
  }
  for (auto& points : d.image) {
    points.resize(n);
    for (auto& p : points) in >> p.x() >> p.y();
  }
  in >> d.fx >> d.fy >> d.cx >> d.cy >> d.k1k2p1p2[0] >> d.k1k2p1p2[1] >> d.k1k2p1p2[2] >>
      d.k1k2p1p2[3];
  for (int i = 0; i < d.num_images; ++i) {
    double v[9];
    for (double& x : v) in >> x;
    Eigen::Matrix3d R;
    // The file stores R transposed (OpenCV reads val[j * 3 + i]).
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = v[c * 3 + r];
    }
    d.R_cam_board.push_back(R);
  }
  for (int i = 0; i < d.num_images; ++i) {
    Eigen::Vector3d t;
    in >> t.x() >> t.y() >> t.z();
    d.t_cam_board.push_back(t);
  }
  if (!in) throw std::runtime_error("calib1.dat: truncated");
  return d;
}

TEST(OpenCvReferenceTest, Calib1DatMatchesBouguetWithinOpenCvsTolerances) {
  CAMNET_REQUIRE_SHARED_DATA("opencv_calib/opencv_extra_calib1");
  const Calib1Data ref =
      ReadCalib1(shared_data_dir / "opencv_calib/opencv_extra_calib1/calib1.dat");
  ASSERT_EQ(ref.num_images, 7);
  ASSERT_EQ(ref.flags, 14464);  // CALIB_FIX_K3 | K4 | K5 | K6

  CalibrationData data;
  data.width = ref.width;
  data.height = ref.height;
  for (int i = 0; i < ref.num_images; ++i) {
    PatchView view;
    view.points_target = ref.object[i];
    view.pixels = ref.image[i];
    CalibrationImage image;
    image.t_ns = i;
    image.patches.push_back(view);
    data.images.push_back(image);
  }
  CalibrationOptions options;
  options.free_distortion = {true, true, true, true, false};  // FIX_K3
  options.huber_scale_px = 0.0;
  const CalibrationResult result = CalibrateCamera(data, options);
  ASSERT_TRUE(result.ok()) << result.message;
  std::cout << "calib1.dat: " << result.camera.params.transpose() << " RMS " << result.rms_px
            << "\n";

  // OpenCV's test: every compared value within eps = 0.1 (cvtest::cmpEps2_64f).
  constexpr double kEps = 0.1;
  EXPECT_NEAR(result.camera.fx(), ref.fx, kEps);
  EXPECT_NEAR(result.camera.fy(), ref.fy, kEps);
  EXPECT_NEAR(result.camera.cx(), ref.cx, kEps);
  EXPECT_NEAR(result.camera.cy(), ref.cy, kEps);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(result.camera.params[kIndexK1 + k], ref.k1k2p1p2[k], kEps) << "coefficient " << k;
  }
  ASSERT_EQ(result.images.size(), 7u);
  for (const CalibratedImage& image : result.images) {
    const Eigen::Matrix3d dR = image.T_cam_target.linear() - ref.R_cam_board[image.index];
    EXPECT_LE(dR.cwiseAbs().maxCoeff(), 0.05) << "image " << image.index;
    const Eigen::Vector3d dt = image.T_cam_target.translation() - ref.t_cam_board[image.index];
    EXPECT_LE(dt.cwiseAbs().maxCoeff(), 0.1) << "image " << image.index;
  }
}

}  // namespace
}  // namespace camnet
