#pragma once
// For tests of what happens when the system cannot start a thread: while a ThreadStarvation is
// alive the process's address space is capped a little above what it uses now, so a new
// thread's stack (8 MB by default) cannot be mapped and pthread_create fails with EAGAIN after
// the first few. Root is exempt from RLIMIT_NPROC, but not from RLIMIT_AS. Sanitizers reserve
// terabytes of shadow memory, so under them the tests that need this skip.

#include <sys/resource.h>

#include <fstream>
#include <string>

namespace camnet::testing {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kCanStarveThreads = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kCanStarveThreads = false;
#else
inline constexpr bool kCanStarveThreads = true;
#endif
#else
inline constexpr bool kCanStarveThreads = true;
#endif

class ThreadStarvation {
 public:
  // `margin_bytes` above the current virtual size: room for a couple of thread stacks at most.
  explicit ThreadStarvation(long margin_bytes = 24L << 20) {
    getrlimit(RLIMIT_AS, &saved_);
    rlimit cap = saved_;
    cap.rlim_cur = static_cast<rlim_t>(VirtualBytes() + margin_bytes);
    active_ = setrlimit(RLIMIT_AS, &cap) == 0;
  }
  ~ThreadStarvation() { setrlimit(RLIMIT_AS, &saved_); }
  ThreadStarvation(const ThreadStarvation&) = delete;
  ThreadStarvation& operator=(const ThreadStarvation&) = delete;
  bool active() const { return active_; }

 private:
  static long VirtualBytes() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("VmSize:", 0) == 0) return std::stol(line.substr(7)) * 1024;  // kB
    }
    return 0;
  }
  rlimit saved_{};
  bool active_ = false;
};

}  // namespace camnet::testing
