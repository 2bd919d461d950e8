#pragma once
// What the renderer keeps per camera: the undistorted (pinhole) canvas that
// covers every output pixel, the inverse distortion map from output pixels to
// canvas positions, and the camera's fixed background scene on the canvas.
//
// Canvas pixel (i, j) is the undistorted pixel (origin.x + i, origin.y + j) of
// the pinhole camera with the same K; output pixel uv_d shows the canvas at
// K * UndistortToNormalized(uv_d) - origin.

#include <cstdint>
#include <opencv2/core.hpp>

#include "camnet/camera/camera_model.h"
#include "camnet/sim/render_options.h"

namespace camnet::internal {

struct CameraView {
  CameraModel camera;
  cv::Point origin;          // undistorted pixel of canvas pixel (0, 0)
  cv::Size canvas_size;      // pixels
  cv::Mat map_xy, map_frac;  // cv::remap maps in fixed point (CV_16SC2, CV_16UC1), output size
  cv::Mat background;        // CV_8UC1, canvas_size

  bool SameCamera(const CameraModel& other) const;
};

// Builds the maps and the background (seeded with options.background_seed mixed with the
// camera's intrinsics). Throws std::invalid_argument for an invalid camera, or one whose
// distortion cannot be inverted inside the image or needs an unreasonably large canvas.
CameraView BuildCameraView(const CameraModel& camera, const RenderOptions& options);

// A seed for `camera`'s background: `base` mixed with every byte of the size and intrinsics.
std::uint64_t BackgroundSeed(std::uint64_t base, const CameraModel& camera);

// The fixed background scene: background_level plus, scaled by background_texture, smooth
// value noise (illumination and surfaces) and anti-aliased clutter shapes with sharp edges.
cv::Mat RenderBackground(cv::Size size, const RenderOptions& options, std::uint64_t seed);

}  // namespace camnet::internal
