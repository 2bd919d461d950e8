// The estimate as the Estimator seam reports it, and the full-rate trajectory.

#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/smoother/smoother_impl.h"

namespace camnet {

std::int64_t NetworkSmoother::TimeNs() const { return impl_->t_ns; }

Pose2 NetworkSmoother::RobotPose() const { return impl_->CurrentPose(); }

Mat3 NetworkSmoother::RobotCovariance() const { return impl_->robot_covariance; }

std::vector<int> NetworkSmoother::Cameras() const {
  std::vector<int> ids;
  for (const auto& camera : impl_->graph.cameras) ids.push_back(camera.cam);
  return ids;
}

bool NetworkSmoother::HasCamera(int cam) const { return impl_->graph.FindCamera(cam) != nullptr; }

Pose3 NetworkSmoother::CameraPose(int cam) const {
  const int c = impl_->CameraIndex(cam, "NetworkSmoother::CameraPose");
  return Pose3FromBlock(impl_->graph.cameras[c].pose.data());
}

Mat6 NetworkSmoother::CameraCovariance(int cam) const {
  return impl_->camera_covariance[impl_->CameraIndex(cam, "NetworkSmoother::CameraCovariance")];
}

Eigen::Matrix<double, 9, 9> NetworkSmoother::RobotCameraCovariance(int cam) const {
  const int c = impl_->CameraIndex(cam, "NetworkSmoother::RobotCameraCovariance");
  Eigen::Matrix<double, 9, 9> P;
  P.topLeftCorner<3, 3>() = impl_->robot_covariance;
  P.topRightCorner<3, 6>() = impl_->robot_camera_covariance[c];
  P.bottomLeftCorner<6, 3>() = impl_->robot_camera_covariance[c].transpose();
  P.bottomRightCorner<6, 6>() = impl_->camera_covariance[c];
  return P;
}

CameraModel NetworkSmoother::Intrinsics(int cam) const {
  int c = impl_->CameraIndex(cam, "NetworkSmoother::Intrinsics");
  if (impl_->graph.cameras[c].lens >= 0) c = impl_->graph.cameras[c].lens;
  return impl_->graph.cameras[c].model;
}

IntrinsicsCovariance NetworkSmoother::IntrinsicsCovarianceOf(int cam) const {
  int c = impl_->CameraIndex(cam, "NetworkSmoother::IntrinsicsCovarianceOf");
  if (!impl_->graph.cameras[c].solved) return IntrinsicsCovariance::Zero();
  if (impl_->graph.cameras[c].lens >= 0) c = impl_->graph.cameras[c].lens;
  return impl_->intrinsics_covariance[c];
}

std::vector<StampedPose2> NetworkSmoother::Trajectory() const {
  const auto& g = impl_->graph;
  std::vector<StampedPose2> trajectory;
  trajectory.reserve(g.steps.size());
  for (const auto& step : g.steps) {
    const Pose2 node = Pose2FromBlock(g.nodes[step.node].pose.data());
    Pose2 pose = Compose(node, step.offset);
    const bool on_node = step.distance_m == 0.0 && step.turn_rad == 0.0;
    const std::size_t next = static_cast<std::size_t>(step.node) + 1;
    if (!on_node && next < g.nodes.size()) {
      // Between two keyframes: dead reckoning from the first would end at `predicted`; the
      // solve put the second keyframe elsewhere. Spread that correction along the segment in
      // proportion to the distance travelled (or the angle turned, for a turn in place), so the
      // trajectory meets both keyframes and has no step at either.
      const auto& end = g.nodes[next];
      const Pose2 predicted = Compose(node, end.increment);
      const Pose2 actual = Pose2FromBlock(end.pose.data());
      double fraction = 1.0;
      if (end.distance_m > 0.0) {
        fraction = step.distance_m / end.distance_m;
      } else if (end.turn_rad > 0.0) {
        fraction = step.turn_rad / end.turn_rad;
      }
      pose.x += fraction * (actual.x - predicted.x);
      pose.y += fraction * (actual.y - predicted.y);
      pose.theta = WrapAngle(pose.theta + fraction * WrapAngle(actual.theta - predicted.theta));
    }
    trajectory.push_back(StampedPose2{step.t_ns, pose});
  }
  return trajectory;
}

int NetworkSmoother::NumRobotPoses() const { return static_cast<int>(impl_->graph.nodes.size()); }

const SmootherOptions& NetworkSmoother::options() const { return impl_->options; }

}  // namespace camnet
