// Intrinsics errors against the ground truth (camnet/eval/intrinsics_errors.h).

#include "camnet/eval/intrinsics_errors.h"

#include <cmath>

namespace camnet {

IntrinsicsErrors ComputeIntrinsicsErrors(const MapEstimate& map, const GroundTruth& truth) {
  IntrinsicsErrors out;
  double focal = 0.0, principal = 0.0;
  for (const CameraPoseEstimate& c : map.cameras) {
    if (!c.intrinsics) continue;
    for (const CameraTruth& t : truth.cameras) {
      if (t.cam != c.cam) continue;
      const IntrinsicsVector e = c.intrinsics->camera.params - t.camera.params;
      focal += e[kIndexFx] * e[kIndexFx] + e[kIndexFy] * e[kIndexFy];
      principal += e[kIndexCx] * e[kIndexCx] + e[kIndexCy] * e[kIndexCy];
      out.cameras.push_back({c.cam, e});
    }
  }
  const int n = static_cast<int>(out.cameras.size());
  if (n > 0) {
    out.focal_rmse_px = std::sqrt(focal / (2 * n));
    out.principal_point_rmse_px = std::sqrt(principal / (2 * n));
  }
  return out;
}

}  // namespace camnet
