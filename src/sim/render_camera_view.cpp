#include "render_camera_view.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace camnet::internal {
namespace {

// The canvas may extend this far beyond the image on each axis (as a multiple of the image
// size); beyond it the distortion is not the mild lens model the renderer is meant for.
constexpr int kMaxCanvasScale = 4;
// Canvas pixels kept beyond the outermost mapped position, so bilinear sampling and the
// antialiased target edges never read outside the canvas.
constexpr int kCanvasPad = 2;

std::uint64_t MixBits(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

bool CameraView::SameCamera(const CameraModel& other) const {
  return camera.width == other.width && camera.height == other.height &&
         camera.params == other.params;
}

std::uint64_t BackgroundSeed(std::uint64_t base, const CameraModel& camera) {
  std::uint64_t h = MixBits(base);
  h = MixBits(h ^ static_cast<std::uint64_t>(camera.width));
  h = MixBits(h ^ static_cast<std::uint64_t>(camera.height));
  for (int i = 0; i < kNumIntrinsics; ++i) {
    std::uint64_t bits = 0;
    const double value = camera.params[i];
    std::memcpy(&bits, &value, sizeof(bits));
    h = MixBits(h ^ bits);
  }
  return h;
}

CameraView BuildCameraView(const CameraModel& camera, const RenderOptions& options) {
  camera.Validate();
  const int width = camera.width;
  const int height = camera.height;
  cv::Mat map_x(height, width, CV_32FC1);
  cv::Mat map_y(height, width, CV_32FC1);
  double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
  double v_min = u_min, v_max = -u_min;
  for (int v = 0; v < height; ++v) {
    auto* row_x = map_x.ptr<float>(v);
    auto* row_y = map_y.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      Eigen::Vector2d xy;
      try {
        xy = camera.UndistortToNormalized(Eigen::Vector2d(u, v));
      } catch (const std::runtime_error& e) {
        throw std::invalid_argument(std::string("Renderer: the camera's distortion has no inverse "
                                                "inside the image: ") +
                                    e.what());
      }
      const double u_pinhole = camera.fx() * xy.x() + camera.cx();
      const double v_pinhole = camera.fy() * xy.y() + camera.cy();
      row_x[u] = static_cast<float>(u_pinhole);
      row_y[u] = static_cast<float>(v_pinhole);
      u_min = std::min(u_min, u_pinhole);
      u_max = std::max(u_max, u_pinhole);
      v_min = std::min(v_min, v_pinhole);
      v_max = std::max(v_max, v_pinhole);
    }
  }

  CameraView view;
  view.camera = camera;
  view.origin = cv::Point(static_cast<int>(std::floor(u_min)) - kCanvasPad,
                          static_cast<int>(std::floor(v_min)) - kCanvasPad);
  view.canvas_size = cv::Size(static_cast<int>(std::ceil(u_max)) + kCanvasPad + 1 - view.origin.x,
                              static_cast<int>(std::ceil(v_max)) + kCanvasPad + 1 - view.origin.y);
  if (view.canvas_size.width > kMaxCanvasScale * width ||
      view.canvas_size.height > kMaxCanvasScale * height) {
    std::ostringstream msg;
    msg << "Renderer: the camera's distortion spreads the " << width << "x" << height
        << " image over a " << view.canvas_size.width << "x" << view.canvas_size.height
        << " pinhole canvas (more than " << kMaxCanvasScale << " times the image)";
    throw std::invalid_argument(msg.str());
  }
  map_x -= static_cast<float>(view.origin.x);
  map_y -= static_cast<float>(view.origin.y);
  // Fixed-point maps (1/32 px, cv::remap's own resolution) halve the remap time.
  cv::convertMaps(map_x, map_y, view.map_xy, view.map_frac, CV_16SC2);
  view.background =
      RenderBackground(view.canvas_size, options, BackgroundSeed(options.background_seed, camera));
  return view;
}

}  // namespace camnet::internal
