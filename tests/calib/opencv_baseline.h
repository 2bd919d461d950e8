#pragma once
// The baseline the calibrator is compared with: cv::calibrateCamera on the planar views of the
// same detections, one view per (image, panel) with the panel's own plane coordinates, i.e.
// without the knowledge that the panels of an image are rigidly connected. Same distortion
// model as ours, as far as OpenCV's flags allow (p1 and p2 are free or fixed together).
//
// Termination matters here. The per-view problem (6 pose unknowns per panel view, 60 views for
// a Rotation-only run) is nearly singular: OpenCV's Levenberg-Marquardt creeps along a flat
// valley, lowering the RMS in the 6th digit while cy drifts by tens of pixels, and its EPS test
// (relative parameter change) never fires, so it always runs max_iterations at 0.1-0.15 s each.
// The default is OpenCV's own default criteria (30 iterations, DBL_EPSILON), what a user gets;
// tests/bench/bench_calibration.cpp also reports 100 iterations (the earlier setting: 10-15 s per
// run, which made the 20-seed test take 155 s).

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <array>
#include <cfloat>
#include <chrono>

#include "camnet/calib/calibration_data.h"
#include "camnet/camera/camera_model.h"

namespace camnet::testing {

struct OpenCvCalibration {
  bool ok = false;
  CameraModel camera;
  double rms_px = 0.0;  // calibrateCamera's return value: sqrt(sum |e|^2 / N)
  int num_views = 0;
  double seconds = 0.0;  // calibrateCamera alone
};

inline int OpenCvFlags(const std::array<bool, 5>& free) {
  int flags = 0;
  if (!free[0]) flags |= cv::CALIB_FIX_K1;
  if (!free[1]) flags |= cv::CALIB_FIX_K2;
  if (!free[2] && !free[3]) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (!free[4]) flags |= cv::CALIB_FIX_K3;
  return flags;
}

inline OpenCvCalibration CalibrateWithOpenCv(const CalibrationData& data,
                                             const std::array<bool, 5>& free_distortion,
                                             int min_points_per_view = 8, int max_iterations = 30) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const CalibrationImage& calibration_image : data.images) {
    for (const PatchView& patch : calibration_image.patches) {
      if (static_cast<int>(patch.size()) < min_points_per_view) continue;
      std::vector<cv::Point3f> o;
      std::vector<cv::Point2f> i;
      const std::vector<Eigen::Vector2d> on_plane = patch.PointsOnPlane();
      for (std::size_t k = 0; k < patch.size(); ++k) {
        o.emplace_back(static_cast<float>(on_plane[k].x()), static_cast<float>(on_plane[k].y()),
                       0.0f);
        i.emplace_back(static_cast<float>(patch.pixels[k].x()),
                       static_cast<float>(patch.pixels[k].y()));
      }
      object.push_back(std::move(o));
      image.push_back(std::move(i));
    }
  }
  OpenCvCalibration out;
  out.num_views = static_cast<int>(object.size());
  out.camera.width = data.width;
  out.camera.height = data.height;
  if (object.empty()) return out;
  cv::Mat K, dist, rvecs, tvecs;
  const auto start = std::chrono::steady_clock::now();
  try {
    out.rms_px =
        cv::calibrateCamera(object, image, cv::Size(data.width, data.height), K, dist, rvecs, tvecs,
                            OpenCvFlags(free_distortion),
                            cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                             max_iterations, DBL_EPSILON));
  } catch (const cv::Exception&) {
    return out;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.camera.params << K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2),
      K.at<double>(1, 2), dist.at<double>(0), dist.at<double>(1), dist.at<double>(2),
      dist.at<double>(3), dist.at<double>(4);
  out.ok = out.camera.params.allFinite();
  return out;
}

}  // namespace camnet::testing
