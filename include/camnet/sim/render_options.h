#pragma once
// Settings of the rendered observation path (renderer.h): how the target, the
// scene behind it and the sensor look. Grey levels are 8-bit (0 = black,
// 255 = white) before the exposure gain; keep white_level * exposure_max below
// 255 or the tags' white saturates and the blurred edges stop being symmetric.

#include <cstdint>

namespace camnet {

struct RenderOptions {
  // Samples per pixel along each axis (anti-aliasing), 1..8. The target is
  // point-sampled on an s x s grid per pixel and box-averaged.
  int supersample = 3;
  // Standard deviation of the Gaussian optical blur, output pixels, >= 0 (0 = none).
  double blur_sigma_px = 0.5;
  // Standard deviation of the additive Gaussian sensor noise, grey levels, >= 0.
  double noise_sigma = 2.0;
  // Per-image exposure gain, drawn uniformly from [exposure_min, exposure_max]; 0 < min <= max.
  double exposure_min = 0.85;
  double exposure_max = 1.15;
  // Contrast of the background scene, 0..1: 0 = flat background_level, 1 = full value
  // noise plus clutter shapes (edges the detector has to reject).
  double background_texture = 1.0;
  // Seeds the background scene. The scene is fixed per camera (this seed mixed with the
  // camera's intrinsics), as for a real fixed camera; the per-image seed of Render() drives
  // only the exposure and the noise.
  std::uint64_t background_seed = 0;
  // Draw the plates that carry the panels: a plate_margin_m rim around each panel and the
  // plate's back where a panel faces away from the camera.
  bool draw_plate_edges = true;
  // How far the plate extends beyond each panel edge, metres, >= 0.
  double plate_margin_m = 0.006;
  // Brightness of a panel decreases with its viewing angle (light from the camera's side):
  // gain = 1 - panel_shading * (1 - cos(angle)), 0..1.
  double panel_shading = 0.3;
  // Grey levels, 0..255, black_level < white_level.
  double white_level = 200.0;       // panel paper and the tags' white modules
  double black_level = 25.0;        // the tags' black modules
  double plate_level = 95.0;        // plate rims and backs
  double background_level = 120.0;  // mean of the background scene
  // Quads (panels, plates) with a corner closer than this to the camera plane, metres, are
  // not drawn: a plane crossing the camera's z = 0 has no valid homography, and at that range
  // no tag fits in the image anyway. > 0.
  double near_clip_m = 0.05;
  // Cameras whose distortion maps and background are kept (about 2 MB each at 640x480), >= 1.
  int max_cached_cameras = 16;

  // Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

}  // namespace camnet
