#include "camnet/explore/belief_snapshot.h"

#include <algorithm>

namespace camnet {

BeliefSnapshot BeliefSnapshot::Of(const Estimator& belief, std::vector<int> cams) {
  if (cams.empty()) cams = belief.Cameras();
  BeliefSnapshot s;
  s.robot = belief.RobotPose();
  s.cams = std::move(cams);
  for (int cam : s.cams) s.T_world_cam.push_back(belief.CameraPose(cam));
  s.covariance = belief.RobotCamerasCovariance(s.cams);
  return s;
}

int BeliefSnapshot::IndexOf(int cam) const {
  const auto it = std::find(cams.begin(), cams.end(), cam);
  return it == cams.end() ? -1 : static_cast<int>(it - cams.begin());
}

}  // namespace camnet
