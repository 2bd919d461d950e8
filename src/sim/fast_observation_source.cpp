#include "camnet/sim/fast_observation_source.h"

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace camnet {

void FastObservationOptions::Validate() const {
  visibility.Validate();
  if (!(pixel_sigma >= 0.0) || !std::isfinite(pixel_sigma)) {
    throw std::invalid_argument("FastObservationOptions: pixel_sigma must be >= 0");
  }
}

FastObservationSource::FastObservationSource(std::vector<WorldCamera> cameras,
                                             const TargetModel& target,
                                             FastObservationOptions options,
                                             std::shared_ptr<const Occluder> occluder)
    : cameras_(std::move(cameras)),
      options_(options),
      visibility_(target, options.visibility, std::move(occluder)) {
  options_.Validate();
  std::set<int> ids;
  for (const WorldCamera& c : cameras_) {
    if (!ids.insert(c.id).second) {
      throw std::invalid_argument("FastObservationSource: duplicate camera id " +
                                  std::to_string(c.id));
    }
    c.camera.Validate();
  }
}

ImageObservation FastObservationSource::Observe(const ObservationRequest& request) const {
  const WorldCamera& camera = FindCamera(cameras_, request.cam);
  ImageObservation obs;
  obs.cam = request.cam;
  obs.t_ns = request.t_ns;
  std::mt19937_64 rng(request.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const ProjectedTag& tag : visibility_.Visible(camera, Lift(request.T_world_robot))) {
    TagObservation t;
    t.tag_id = tag.tag_id;
    bool inside = true;
    for (int k = 0; k < 4; ++k) {
      const double du = noise(rng) * options_.pixel_sigma;
      const double dv = noise(rng) * options_.pixel_sigma;
      t.corners[k] = tag.corners[k] + Eigen::Vector2d(du, dv);
      inside = inside && camera.camera.InImage(t.corners[k]);
    }
    // A detector reports only corners inside its image (the dataset reader refuses any other),
    // so noise that pushes a corner over the border (only with image_margin_px of a few
    // pixel_sigma or less) loses the tag. All four draws are made first: the other tags' noise
    // stays the same.
    if (inside) obs.tags.push_back(t);
  }
  return obs;
}

}  // namespace camnet
