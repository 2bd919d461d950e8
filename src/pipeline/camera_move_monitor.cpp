#include "pipeline/camera_move_monitor.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace camnet::pipeline_internal {

std::optional<CameraMoveReport> CameraMoveMonitor::Add(int cam, std::int64_t t_ns, bool accepted,
                                                       double chi2) {
  if (window_ <= 0 || std::isnan(chi2)) return std::nullopt;
  std::deque<Entry>& recent = recent_[cam];
  recent.push_back({t_ns, !accepted, chi2});
  if (static_cast<int>(recent.size()) > window_) recent.pop_front();
  int gated = 0;
  for (const Entry& e : recent) gated += e.gated ? 1 : 0;
  if (gated < min_gated_) return std::nullopt;
  CameraMoveReport report;
  report.cam = cam;
  report.t_detected_ns = t_ns;
  report.window = static_cast<int>(recent.size());
  report.gated = gated;
  for (const Entry& e : recent) {
    if (e.gated) {
      report.t_onset_ns = e.t_ns;
      break;
    }
  }
  std::vector<double> values;
  for (const Entry& e : recent) values.push_back(e.chi2);
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  report.median_chi2 = n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
  recent.clear();
  return report;
}

}  // namespace camnet::pipeline_internal
