#pragma once
// Faults injected into a simulated run (the scenario's `faults:` section, docs/reliability.md),
// to test that the estimators survive them: outlier detections (a tag reported with a wrong id,
// or with its corners displaced by tens of pixels), a camera bumped to a new pose in the middle
// of the run, images missing for a stretch, and a jump of the odometry's clock. Every draw
// comes from the image's own seed (ImageSeed), so a faulty run is as reproducible as a clean one.
//
// Outliers hit the detections of calibrated cameras only (not the calibration images: the
// calibration is a separate, supervised step; docs/reliability.md says why).

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/core/image_observation.h"

namespace camnet {

class TargetModel;

// Camera `cam` is bumped at t_s (seconds after the run's start): its pose becomes
// T_world_cam' = (t + translation_m, R Exp(rotation_deg in the camera frame)).
struct CameraMove {
  int cam = 0;
  double t_s = 0.0;
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  // world frame
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();   // rotation vector, camera frame
};

// Camera `cam` (-1: every camera) takes no image in [begin_s, end_s] after the run's start.
struct ImageGap {
  int cam = -1;
  double begin_s = 0.0;
  double end_s = 0.0;
};

// From t_s after the run's start on, the odometry's time stamps are off by jump_s (the
// images and the ground truth keep the true clock). A negative jump makes them go backwards.
struct ClockJump {
  double t_s = 0.0;
  double jump_s = 0.0;
};

struct FaultOptions {
  // Fraction of the reported tags (of calibrated cameras) whose id is replaced by another id of
  // the target that the image does not show, in [0, 1].
  double wrong_tag_id_fraction = 0.0;
  // Fraction of the reported tags whose four corners are each displaced by a vector of length
  // corner_displacement_px in a uniformly random direction, in [0, 1].
  double corrupted_corner_fraction = 0.0;
  double corner_displacement_px = 30.0;  // > 0
  std::vector<CameraMove> camera_moves;  // at most one per camera
  std::vector<ImageGap> image_gaps;
  std::vector<ClockJump> clock_jumps;  // at most one

  bool Any() const;
  void Validate() const;  // std::invalid_argument naming the field
};

// The outliers of one image, drawn from `seed` (the image's seed): each tag is independently
// given a wrong id (an id on `target` not otherwise in the image) with probability
// wrong_tag_id_fraction, else displaced corners with probability corrupted_corner_fraction.
// A displaced corner stays inside `camera`'s image: a displacement that would cross the border
// is reflected at it (the distance is kept while it is under half the image size). Returns the
// number of tags changed.
int ApplyOutliers(const FaultOptions& faults, const TargetModel& target, const CameraModel& camera,
                  std::uint64_t seed, ImageObservation* observation);

// Whether camera `cam` takes an image at `t_ns` (`start_ns` is the run's start).
bool ImageMissing(const FaultOptions& faults, int cam, std::int64_t t_ns, std::int64_t start_ns);

}  // namespace camnet
