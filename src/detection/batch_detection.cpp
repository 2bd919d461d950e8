#include "camnet/detection/batch_detection.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>

#include "camnet/core/limits.h"
#include "camnet/core/worker_threads.h"
#include "camnet/detection/gray_image_view.h"

namespace camnet {

DetectionTotals Summarize(const std::vector<DetectionResult>& results) {
  DetectionTotals totals;
  totals.num_images = results.size();
  for (const DetectionResult& r : results) {
    if (!r.observation.tags.empty()) ++totals.num_images_with_tags;
    totals.num_tags += r.observation.tags.size();
    totals.num_decoded += static_cast<std::size_t>(r.num_decoded);
    totals.num_low_margin += static_cast<std::size_t>(r.num_low_margin);
    totals.num_not_on_target += static_cast<std::size_t>(r.num_not_on_target);
    totals.num_duplicate_ids += r.duplicate_ids.size();
    totals.num_duplicates_dropped += static_cast<std::size_t>(r.num_duplicates_dropped);
  }
  return totals;
}

std::vector<DetectionResult> DetectImageFiles(const std::vector<ImageJob>& jobs,
                                              const DetectorOptions& options,
                                              const TargetModel* target, int num_workers,
                                              const DetectionProgress& progress) {
  options.Validate();
  limits::CheckThreadCount("DetectImageFiles num_workers", num_workers);
  if (target != nullptr && target->family() != options.family) {
    throw std::invalid_argument("DetectImageFiles: the target's tags are " + target->family() +
                                " but the detector decodes " + options.family);
  }
  const std::size_t total = jobs.size();
  std::vector<DetectionResult> results(total);
  if (progress) progress(0, total);
  if (total == 0) return results;

  // Workers take the next job index from a shared counter (images differ in
  // cost, so static splitting would leave one core idle at the end) and write
  // into their own slot of `results`; only the counters are shared.
  std::atomic<std::size_t> next_job{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable finished_one;
  std::size_t num_done = 0;
  std::size_t num_running = 0;
  std::exception_ptr first_error;

  auto work = [&] {
    try {
      TagDetector detector(options);
      while (!stop.load()) {
        const std::size_t i = next_job.fetch_add(1);
        if (i >= total) break;
        const GrayImage image = LoadGrayImage(jobs[i].file);
        results[i] = detector.Detect(ViewOf(image), jobs[i].cam, jobs[i].t_ns, target);
        std::lock_guard<std::mutex> lock(mutex);
        ++num_done;
        finished_one.notify_one();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first_error) first_error = std::current_exception();
      stop.store(true);
    }
    std::lock_guard<std::mutex> lock(mutex);
    --num_running;
    finished_one.notify_one();
  };

  const std::size_t num_threads =
      std::min<std::size_t>(static_cast<std::size_t>(num_workers), total);
  {
    std::lock_guard<std::mutex> lock(mutex);
    num_running = num_threads;
  }
  std::vector<std::thread> threads = StartWorkerThreads(
      static_cast<int>(num_threads), work, [&] { stop.store(true); }, "detecting tags");
  JoinOnExit join(&threads);

  // The calling thread only reports progress, so a progress callback never
  // runs concurrently with itself and need not be thread-safe. An exception
  // from the callback stops the workers like a worker's own error would.
  std::size_t reported = 0;
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (num_running > 0) {
      finished_one.wait(lock, [&] { return num_done != reported || num_running == 0; });
      if (num_done == reported) continue;
      reported = num_done;
      if (first_error || !progress) continue;
      lock.unlock();
      try {
        progress(reported, total);
      } catch (...) {
        stop.store(true);
        lock.lock();
        if (!first_error) first_error = std::current_exception();
        continue;
      }
      lock.lock();
    }
  }
  for (std::thread& thread : threads) thread.join();
  if (first_error) std::rethrow_exception(first_error);
  if (progress && reported != total) progress(total, total);
  return results;
}

std::vector<ImageObservation> TimeOrderedObservations(const std::vector<DetectionResult>& results) {
  std::vector<ImageObservation> observations;
  observations.reserve(results.size());
  for (const DetectionResult& r : results) observations.push_back(r.observation);
  std::stable_sort(observations.begin(), observations.end(),
                   [](const ImageObservation& a, const ImageObservation& b) {
                     return std::tie(a.t_ns, a.cam) < std::tie(b.t_ns, b.cam);
                   });
  return observations;
}

}  // namespace camnet
