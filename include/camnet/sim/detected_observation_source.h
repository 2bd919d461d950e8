#pragma once
// The rendered observation path behind the ObservationSource seam: render the
// image the camera would take (renderer.h), then run a real detector on it.
// The detector is passed in as a function so the simulator does not depend on
// the detection module (the app or a test wires camnet::TagDetector in).

#include <functional>
#include <memory>
#include <vector>

#include "camnet/sim/observation_source.h"
#include "camnet/sim/renderer.h"
#include "camnet/world/world_camera.h"

namespace camnet {

// Detects the target's tags in one image. Called from several threads at
// once by ObserveAll: keep per-thread state (e.g. one TagDetector per thread,
// thread_local).
using ImageDetector =
    std::function<ImageObservation(const GrayImage& image, int cam, std::int64_t t_ns)>;

class DetectedObservationSource : public ObservationSource {
 public:
  // `threads` < 1 means one per hardware thread (ObserveAll only). Throws
  // std::invalid_argument for a null renderer or detector, or duplicate
  // camera ids.
  DetectedObservationSource(std::vector<WorldCamera> cameras,
                            std::shared_ptr<const Renderer> renderer, ImageDetector detect,
                            int threads = 0);

  // Renders with request.seed and detects. Throws std::out_of_range for an
  // unknown camera.
  ImageObservation Observe(const ObservationRequest& request) const override;
  // Observe on `threads` threads; results in request order.
  std::vector<ImageObservation> ObserveAll(
      const std::vector<ObservationRequest>& requests) const override;

  // The image Observe detects in (for saving or inspection).
  GrayImage Render(const ObservationRequest& request) const;

 private:
  std::vector<WorldCamera> cameras_;
  std::shared_ptr<const Renderer> renderer_;
  ImageDetector detect_;
  int threads_;
};

}  // namespace camnet
