#pragma once
// What a camera reports about the target in one image: every decoded tag with
// its four corners. Both the fast simulator and the real detector produce this,
// and calibration and estimation consume only this.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace camnet {

struct TagObservation {
  int tag_id = -1;
  // OpenCV pixels (centres on integers), AprilTag detection order p0..p3
  // (see camnet/target/target_model.h for where each corner sits on the tag).
  std::array<Eigen::Vector2d, 4> corners = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                            Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
};

struct ImageObservation {
  int cam = 0;            // camera id (the i of cam<i>)
  std::int64_t t_ns = 0;  // image time, ns
  std::vector<TagObservation> tags;
};

}  // namespace camnet
