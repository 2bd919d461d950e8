#pragma once
// Hanging a camera over a node of a generated world (random graphs, floor
// plans): 2.0-2.15 m up, 1.4-1.7 m away horizontally, looking down at the
// height of the target's centre, so the target passes 2.0-2.3 m from the lens
// about 45 deg below it. Higher or closer cameras see the 5.5 cm tags too
// foreshortened to reach 15 px (sqrt of the area). Intrinsics are a webcam's with small per-camera
// differences and mild distortion, drawn from the world's generator.

#include <Eigen/Core>
#include <random>

#include "camnet/world/floor_plan.h"
#include "camnet/world/world_camera.h"

namespace camnet {

struct CameraPlacement {
  double height_min_m = 2.0;  // lens height range, m
  double height_max_m = 2.15;
  double standoff_min_m = 1.4;  // horizontal lens-to-node distance range, m
  double standoff_max_m = 1.7;
  double look_at_height_m = 0.49;      // height of the point the optical axis goes through
  CameraModel lens = DefaultWebcam();  // nominal intrinsics
  double focal_jitter = 0.02;          // relative, fx and fy drawn in (1 +- jitter) * nominal
  double principal_jitter_px = 8.0;    // cx, cy drawn within +- this
  double k1_min = -0.12;               // radial distortion ranges (mild)
  double k1_max = 0.02;
  double k2_max_abs = 0.05;
  double tangential_max_abs = 1e-3;

  void Validate() const;  // std::invalid_argument naming the field
};

// A camera looking at `node`. Without a plan the azimuth is uniform; with one,
// azimuths are tried (from a random start, 10 deg apart) until the lens sits
// in a free cell with a clear line of sight to the node. Throws
// std::runtime_error if no azimuth works.
WorldCamera PlaceCamera(int id, const Eigen::Vector2d& node, const CameraPlacement& placement,
                      std::mt19937_64& rng, const FloorPlan* plan = nullptr);

}  // namespace camnet
