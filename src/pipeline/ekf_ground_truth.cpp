#include "camnet/pipeline/ekf_ground_truth.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

namespace camnet {
namespace {

class GroundTruthForEkf final : public EkfTruth {
 public:
  explicit GroundTruthForEkf(GroundTruth truth) : truth_(std::move(truth)) {}

  Pose2 RobotAt(std::int64_t t_ns) const override {
    const auto it =
        std::upper_bound(truth_.robot.begin(), truth_.robot.end(), t_ns,
                         [](std::int64_t t, const StampedPose2& pose) { return t < pose.t_ns; });
    if (it == truth_.robot.begin()) {
      throw std::out_of_range("ground truth: no robot pose at or before " + std::to_string(t_ns) +
                              " ns");
    }
    return std::prev(it)->pose;
  }

  Pose3 CameraPose(int cam) const override {
    const CameraTruth* camera = truth_.FindCamera(cam);
    if (camera == nullptr) {
      throw std::out_of_range("ground truth: no camera " + std::to_string(cam));
    }
    return camera->T_world_cam;
  }

 private:
  GroundTruth truth_;
};

}  // namespace

std::shared_ptr<const EkfTruth> EkfTruthFromGroundTruth(GroundTruth truth) {
  return std::make_shared<GroundTruthForEkf>(std::move(truth));
}

}  // namespace camnet
