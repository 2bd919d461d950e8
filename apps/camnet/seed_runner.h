#pragma once
// The experiments' loop over seeds: run_seed(seed) for seeds first_seed .. first_seed + n - 1 on
// `threads` workers, progress on stderr, results in seed order. A seed that throws is reported
// with its number after all have run (std::runtime_error), so one bad seed loses no other's work
// silently.

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace camnet::cli {

template <typename Result, typename RunSeed>
std::vector<Result> RunSeeds(int num_seeds, int first_seed, int threads, RunSeed run_seed) {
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
      std::fprintf(stderr, "\rseeds %d/%d", ++done, num_seeds);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  std::fprintf(stderr, "\n");
  if (!error.empty()) throw std::runtime_error(error);
  return results;
}

}  // namespace camnet::cli
