#pragma once
// Random cameras and points for the camera tests. Ranges cover webcams to wide lenses with
// distortion strong enough that every coefficient matters, but not so strong that the radial
// polynomial folds inside the image (then the model itself is not invertible).

#include <random>

#include "camnet/camera/camera_model.h"

namespace camnet::testing {

inline CameraModel RandomCamera(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> size_choice(0, 2);
  static const int kWidths[] = {640, 1280, 752};
  static const int kHeights[] = {480, 720, 480};
  CameraModel camera;
  const int s = size_choice(rng);
  camera.width = kWidths[s];
  camera.height = kHeights[s];
  // fx from 0.9 to 1.5 image widths: horizontal field of view 37..58 degrees.
  const double f = camera.width * (1.2 + 0.3 * unit(rng));
  camera.params << f, f * (1.0 + 0.05 * unit(rng)), 0.5 * camera.width + 30.0 * unit(rng),
      0.5 * camera.height + 30.0 * unit(rng), 0.15 * unit(rng), 0.03 * unit(rng), 0.003 * unit(rng),
      0.003 * unit(rng), 0.005 * unit(rng);
  return camera;
}

// A point in front of the camera whose image is (roughly) inside the image.
inline Eigen::Vector3d RandomPointInView(const CameraModel& camera, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double z = 0.3 + 9.7 * u01(rng);
  const double x = (u01(rng) * camera.width - camera.cx()) / camera.fx();
  const double y = (u01(rng) * camera.height - camera.cy()) / camera.fy();
  return Eigen::Vector3d(x * z, y * z, z);
}

// A pixel uniformly inside the image (OpenCV convention).
inline Eigen::Vector2d RandomPixel(const CameraModel& camera, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  return Eigen::Vector2d(-0.5 + u01(rng) * camera.width, -0.5 + u01(rng) * camera.height);
}

}  // namespace camnet::testing
