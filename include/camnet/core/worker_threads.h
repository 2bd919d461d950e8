#pragma once
// Starting a pool of worker threads so that a thread the system cannot create is an error, not
// a crash: std::thread's constructor throws std::system_error when pthread_create fails (too
// many threads, no memory for a stack), and a pool that lets that escape destroys the threads
// already running while they are joinable, which calls std::terminate. Here the running ones
// are told to stop and joined first, and the error names the pool and the system's reason.

#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace camnet {

// Starts `count` threads running `worker()`. When thread k cannot start: calls `stop()` (after
// which every worker must return soon), joins the k already running, and throws
// std::runtime_error "<what>: cannot start thread k+1 of count: <reason>".
template <typename Worker, typename Stop>
std::vector<std::thread> StartWorkerThreads(int count, const Worker& worker, Stop&& stop,
                                            std::string_view what) {
  std::vector<std::thread> pool;
  pool.reserve(count > 0 ? static_cast<std::size_t>(count) : 0);
  for (int t = 0; t < count; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      stop();
      for (std::thread& running : pool) running.join();
      throw std::runtime_error(std::string(what) + ": cannot start thread " +
                               std::to_string(t + 1) + " of " + std::to_string(count) + ": " +
                               e.what());
    }
  }
  return pool;
}

// Joins every thread of `pool` that is still joinable (on the way out of a scope that may throw
// between starting and joining).
class JoinOnExit {
 public:
  explicit JoinOnExit(std::vector<std::thread>* pool) : pool_(pool) {}
  ~JoinOnExit() {
    for (std::thread& t : *pool_) {
      if (t.joinable()) t.join();
    }
  }
  JoinOnExit(const JoinOnExit&) = delete;
  JoinOnExit& operator=(const JoinOnExit&) = delete;

 private:
  std::vector<std::thread>* pool_;
};

}  // namespace camnet
