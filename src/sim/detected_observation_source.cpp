#include "camnet/sim/detected_observation_source.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "camnet/core/limits.h"
#include "camnet/core/worker_threads.h"
#include "camnet/geometry/pose2.h"

namespace camnet {

DetectedObservationSource::DetectedObservationSource(std::vector<WorldCamera> cameras,
                                                     std::shared_ptr<const Renderer> renderer,
                                                     ImageDetector detect, int threads)
    : cameras_(std::move(cameras)),
      renderer_(std::move(renderer)),
      detect_(std::move(detect)),
      threads_(threads) {
  if (!renderer_) throw std::invalid_argument("DetectedObservationSource: no renderer");
  if (!detect_) throw std::invalid_argument("DetectedObservationSource: no detector");
  std::set<int> ids;
  for (const WorldCamera& c : cameras_) {
    if (!ids.insert(c.id).second) {
      throw std::invalid_argument("DetectedObservationSource: duplicate camera id " +
                                  std::to_string(c.id));
    }
  }
  if (threads_ < 1) {
    threads_ = std::min(limits::kMaxThreads,
                        static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  }
  limits::CheckThreadCount("DetectedObservationSource threads", threads_);
}

GrayImage DetectedObservationSource::Render(const ObservationRequest& request) const {
  const WorldCamera& camera = FindCamera(cameras_, request.cam);
  const Eigen::Isometry3d T_cam_robot =
      camera.T_world_cam.inverse(Eigen::Isometry) * Lift(request.T_world_robot);
  return renderer_->Render(camera.camera, T_cam_robot, request.seed);
}

ImageObservation DetectedObservationSource::Observe(const ObservationRequest& request) const {
  ImageObservation obs = detect_(Render(request), request.cam, request.t_ns);
  obs.cam = request.cam;
  obs.t_ns = request.t_ns;
  return obs;
}

std::vector<ImageObservation> DetectedObservationSource::ObserveAll(
    const std::vector<ObservationRequest>& requests) const {
  std::vector<ImageObservation> out(requests.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t i = next++; i < requests.size(); i = next++) {
      try {
        out[i] = Observe(requests[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = requests.size();
      }
    }
  };
  const int n =
      std::min<int>(threads_, static_cast<int>(std::max<std::size_t>(requests.size(), 1)));
  std::vector<std::thread> pool = StartWorkerThreads(
      n, worker, [&] { next = requests.size(); }, "detecting in rendered images");
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace camnet
