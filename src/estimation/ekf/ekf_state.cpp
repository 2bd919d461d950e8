#include "camnet/estimation/ekf/ekf_state.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "estimation/ekf/covariance_check.h"

namespace camnet {

EkfState::EkfState(const Pose2& T_world_robot, const Mat3& robot_covariance, std::int64_t t_ns)
    : robot_(T_world_robot), t_ns_(t_ns) {
  if (!std::isfinite(robot_.x) || !std::isfinite(robot_.y) || !std::isfinite(robot_.theta)) {
    throw std::invalid_argument("EkfState: initial robot pose is not finite");
  }
  robot_.theta = WrapAngle(robot_.theta);
  robot_first_estimate_ = robot_;
  CheckCovariance(robot_covariance, "EkfState: initial robot covariance", 1e-9);
  storage_ = Eigen::MatrixXd::Zero(kRobotSize, kRobotSize);
  storage_.topLeftCorner<3, 3>() = 0.5 * (robot_covariance + robot_covariance.transpose());
}

const EkfCamera* EkfState::FindCamera(int cam) const {
  const auto it = index_of_cam_.find(cam);
  return it == index_of_cam_.end() ? nullptr : &cameras_[it->second];
}

const EkfCamera& EkfState::Camera(int cam) const {
  const EkfCamera* found = FindCamera(cam);
  if (found == nullptr) {
    throw std::invalid_argument("EKF: camera " + std::to_string(cam) + " is not in the map");
  }
  return *found;
}

Mat3 EkfState::RobotCovariance() const {
  return storage_.block<kRobotSize, kRobotSize>(kRobotOffset, kRobotOffset);
}

Mat6 EkfState::CameraCovarianceXyzRpy(int cam) const {
  const int o = Camera(cam).offset;
  return storage_.block<kCameraSize, kCameraSize>(o, o);
}

void EkfState::ReserveCameras(int num_cameras) {
  const int needed = kRobotSize + kCameraSize * num_cameras;
  if (needed <= storage_.rows()) return;
  Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(needed, needed);
  grown.topLeftCorner(dim_, dim_) = storage_.topLeftCorner(dim_, dim_);
  storage_.swap(grown);
}

int EkfState::AppendCamera(int cam, const Vec6& xyz_rpy) {
  if (FindCamera(cam) != nullptr) {
    throw std::invalid_argument("EKF: camera " + std::to_string(cam) + " is already in the map");
  }
  const int num_cameras = static_cast<int>(cameras_.size());
  if (dim_ + kCameraSize > storage_.rows()) {
    ReserveCameras(std::max(num_cameras + 1, 2 * num_cameras));
  }
  const int offset = dim_;
  dim_ += kCameraSize;
  // Storage is zero-filled when it grows and cameras never leave, so the new rows and columns
  // start as zero: the caller fills in the cross-covariances.
  index_of_cam_.emplace(cam, num_cameras);
  cameras_.push_back(EkfCamera{cam, offset, xyz_rpy, xyz_rpy});
  return offset;
}

}  // namespace camnet
