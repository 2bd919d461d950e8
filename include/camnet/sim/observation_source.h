#pragma once
// The seam between the simulator and how observations are made. The
// simulator decides when a camera takes an image (and of what true robot
// pose); an ObservationSource turns that into what the camera reports. Two
// implementations: the fast corner-level path (fast_observation_source.h) and
// the rendered path (render an image, run a real detector:
// detected_observation_source.h). Downstream code sees ImageObservation only.

#include <cstdint>
#include <vector>

#include "camnet/core/image_observation.h"
#include "camnet/geometry/pose2.h"

namespace camnet {

struct ObservationRequest {
  int cam = 0;
  std::int64_t t_ns = 0;
  Pose2 T_world_robot;     // true robot pose at t_ns
  std::uint64_t seed = 0;  // all randomness of this one image (pixel/sensor noise)
};

class ObservationSource {
 public:
  virtual ~ObservationSource() = default;

  // What camera request.cam reports. Depends on the request only (its seed
  // included), never on call order, so requests may be served in any order or
  // in parallel. Must be thread-safe.
  virtual ImageObservation Observe(const ObservationRequest& request) const = 0;

  // Observe for each request, results in request order. The default runs them
  // one after the other; implementations may parallelize.
  virtual std::vector<ImageObservation> ObserveAll(
      const std::vector<ObservationRequest>& requests) const;
};

// A 64-bit seed for one image from the run's seed and the image's identity
// (SplitMix64 mixing), so every image has its own independent noise stream.
std::uint64_t ImageSeed(std::uint64_t run_seed, int cam, std::int64_t t_ns);

}  // namespace camnet
