#pragma once
// The studies' loop over seeds: run_seed(seed) for seeds first_seed .. first_seed + n - 1 on
// `threads` workers, results in seed order, `progress(done, n)` after each seed (on a worker
// thread, one call at a time). A seed that throws is reported with its number after all have
// run (std::runtime_error), so one bad seed loses no other's work silently.

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "camnet/core/limits.h"
#include "camnet/core/worker_threads.h"

namespace camnet {

using SeedProgress = std::function<void(int done, int total)>;

template <typename Result, typename RunSeed>
std::vector<Result> RunSeeds(int num_seeds, int first_seed, int threads, RunSeed run_seed,
                             const SeedProgress& progress = {}) {
  std::vector<Result> results(num_seeds);
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex error_mutex;
  std::string error;
  auto worker = [&] {
    for (int i = next++; i < num_seeds; i = next++) {
      try {
        results[i] = run_seed(first_seed + i);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = "seed " + std::to_string(first_seed + i) + ": " + e.what();
      }
      std::lock_guard<std::mutex> lock(error_mutex);
      ++done;
      if (progress) progress(done, num_seeds);
    }
  };
  // No more workers than seeds; a worker the system cannot start ends the study cleanly (the
  // running ones finish their seed first) instead of leaving joinable threads behind.
  limits::CheckThreadCount("threads", threads);
  limits::CheckRange("seeds", num_seeds, 1, limits::kMaxSeeds);
  std::vector<std::thread> pool = StartWorkerThreads(
      std::min(threads, num_seeds), worker, [&] { next = num_seeds; }, "running the seeds");
  for (std::thread& t : pool) t.join();
  if (!error.empty()) throw std::runtime_error(error);
  return results;
}

}  // namespace camnet
