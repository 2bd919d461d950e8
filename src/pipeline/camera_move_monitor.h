#pragma once
// The moved-camera test of the estimator feed (MappingPipelineOptions::move_window): per camera
// identity, the latest `window` innovations (gated out or not, with their r^T S^-1 r). Under a
// consistent filter each is gated out with the gate's tail probability p (0.001 at the default
// 99.9 % gate), independently enough that P(at least k of w gated) ~ C(w, k) p^k: 2e-16 for
// k = 6 of w = 10, still 3e-6 if the filter's real rate were p = 0.05. A camera that moved
// by more than its map uncertainty is gated out nearly every time. docs/reliability.md has the
// numbers measured on the office scenario.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>

#include "camnet/io/results.h"

namespace camnet::pipeline_internal {

class CameraMoveMonitor {
 public:
  // window 0: never fires.
  CameraMoveMonitor(int window, int min_gated) : window_(window), min_gated_(min_gated) {}

  // One Observe of camera identity `cam` (chi2 NaN: the back-end does not gate online, and the
  // test never fires). Returns the report (new_cam unset) when this innovation completes the
  // evidence; the camera's window is then cleared.
  std::optional<CameraMoveReport> Add(int cam, std::int64_t t_ns, bool accepted, double chi2);

 private:
  struct Entry {
    std::int64_t t_ns;
    bool gated;
    double chi2;
  };
  int window_;
  int min_gated_;
  std::map<int, std::deque<Entry>> recent_;
};

}  // namespace camnet::pipeline_internal
