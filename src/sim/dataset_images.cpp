#include "camnet/sim/dataset_images.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "camnet/core/limits.h"
#include "camnet/core/worker_threads.h"
#include "camnet/geometry/pose2.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/io/png.h"

namespace camnet {

std::string ImageFileName(std::int64_t t_ns) { return std::to_string(t_ns) + ".png"; }

std::map<int, std::vector<ImageRecord>> RenderDatasetImages(
    const std::filesystem::path& dataset_dir, const Renderer& renderer,
    const std::vector<WorldCamera>& cameras, const std::vector<ObservationRequest>& requests,
    int threads, const std::function<void(double)>& progress) {
  std::map<int, std::vector<ImageRecord>> records;
  for (const ObservationRequest& r : requests) {
    FindCamera(cameras, r.cam);  // unknown cameras fail before any work
    std::filesystem::create_directories(CameraImageFolder(dataset_dir, r.cam));
    records[r.cam].push_back({r.t_ns, ImageFileName(r.t_ns)});
  }
  for (auto& [cam, list] : records) {
    std::sort(list.begin(), list.end(),
              [](const ImageRecord& a, const ImageRecord& b) { return a.t_ns < b.t_ns; });
  }

  if (threads < 1) {
    threads = std::min(limits::kMaxThreads,
                       static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  }
  limits::CheckThreadCount("render threads", threads);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    while (!failed) {
      const std::size_t i = next++;
      if (i >= requests.size()) return;
      try {
        const ObservationRequest& r = requests[i];
        const WorldCamera& camera = FindCamera(cameras, r.cam);
        const Eigen::Isometry3d T_cam_robot =
            camera.T_world_cam.inverse(Eigen::Isometry) * Lift(r.T_world_robot);
        const GrayImage image = renderer.Render(camera.camera, T_cam_robot, r.seed);
        WritePng(CameraImageFolder(dataset_dir, r.cam) / ImageFileName(r.t_ns), image);
        ++done;
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool = StartWorkerThreads(
      threads, worker, [&] { failed = true; }, "rendering the images");
  JoinOnExit join(&pool);
  // The caller's thread only reports progress, so callbacks never race.
  while (progress && done < requests.size() && !failed) {
    progress(requests.empty() ? 1.0 : static_cast<double>(done) / requests.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(1.0);
  return records;
}

}  // namespace camnet
