#pragma once
// The rendered observation path: real 8-bit grey images of the robot's target,
// as a fixed camera would see it, for the real AprilTag detector.
//
// Image formation, in order (docs: render_options.h for every knob):
//  1. The pinhole (undistorted) view on a canvas large enough for every output
//     pixel's undistorted position: the camera's fixed background scene, then
//     the target's plates, panels and tags drawn back to front. Each quad is a
//     plane, so it is a homography warp of its texture, point-sampled on an
//     s x s grid per pixel and box-averaged (supersampled anti-aliasing). Tag
//     textures come from libapriltag's apriltag_to_image, upscaled so that a
//     texel is 1-2 samples wide: bilinear sampling then puts every module edge
//     at its exact sub-pixel position.
//  2. Lens distortion by a per-pixel inverse map (cv::remap): output pixel
//     uv_d samples the canvas at K * UndistortToNormalized(uv_d).
//  3. Gaussian optical blur, exposure gain, Gaussian sensor noise, rounding
//     and clamping to 8 bits.
// Pixels follow OpenCV (centres on integers): the detected corners of a clean
// render agree with CameraModel::Project of the true corners.
//
// Thread safety: Render is const and may run on several threads at once; the
// per-camera maps are built once and shared. The OpenCV calls inside use
// OpenCV's own thread pool unless the application sets cv::setNumThreads(1)
// (advisable when it renders on several threads itself); the pixels are the
// same either way.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "camnet/camera/camera_model.h"
#include "camnet/sim/render_options.h"
#include "camnet/target/panel_render.h"
#include "camnet/target/target_model.h"

namespace camnet {

// Row-major 8-bit grey image (width * height pixels, 0 = black): the same type the target's
// panel printer and the detector's GrayImageView use.
using RenderedImage = GrayImage;

class Renderer {
 public:
  // Validates `options` (std::invalid_argument) and precomputes every tag's textures. Throws
  // std::invalid_argument if the target's family is not one libapriltag can draw.
  Renderer(const TargetModel& target, RenderOptions options);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // One image of the target at pose T_cam_robot, camera.width x camera.height. `seed` drives
  // the exposure gain and the sensor noise: the same seed gives the same pixels. The first
  // image of a camera builds its distortion maps and background (about 0.1 s of CPU at
  // 640x480); later ones reuse them (about 5 ms per image). Throws std::invalid_argument for an
  // invalid camera (CameraModel::Validate) or one whose distortion folds over inside the image.
  RenderedImage Render(const CameraModel& camera, const Eigen::Isometry3d& T_cam_robot,
                       std::uint64_t seed) const;

  const RenderOptions& options() const;
  const TargetModel& target() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace camnet
