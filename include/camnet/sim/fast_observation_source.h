#pragma once
// The fast observation path: project every visible tag's corners
// (visibility.h) and add independent Gaussian noise of pixel_sigma to each
// coordinate. About a microsecond per tag; used for datasets, tests and the
// exploration experiments.

#include <memory>
#include <vector>

#include "camnet/sim/observation_source.h"
#include "camnet/world/visibility.h"
#include "camnet/world/world_camera.h"

namespace camnet {

struct FastObservationOptions {
  VisibilityOptions visibility;
  double pixel_sigma = 0.3;  // px, >= 0: corner noise per coordinate

  void Validate() const;  // std::invalid_argument
};

class FastObservationSource : public ObservationSource {
 public:
  // Throws std::invalid_argument for invalid options or duplicate camera ids.
  FastObservationSource(std::vector<WorldCamera> cameras, const TargetModel& target,
                        FastObservationOptions options,
                        std::shared_ptr<const Occluder> occluder = nullptr);

  // Tags sorted by id, as the detector reports them. Throws std::out_of_range
  // for an unknown camera.
  ImageObservation Observe(const ObservationRequest& request) const override;

  const VisibilityModel& visibility() const { return visibility_; }
  const std::vector<WorldCamera>& cameras() const { return cameras_; }

 private:
  std::vector<WorldCamera> cameras_;
  FastObservationOptions options_;
  VisibilityModel visibility_;
};

}  // namespace camnet
