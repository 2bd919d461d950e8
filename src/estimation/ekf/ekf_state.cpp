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

int EkfState::AppendBlock(int size) {
  if (dim_ + size > storage_.rows()) {
    // Geometric growth: adding n blocks copies O(n^2) entries in total, not O(n^3).
    const int num_blocks = static_cast<int>(cameras_.size() + clones_.size());
    const int wanted = std::max(num_blocks + 1, 2 * num_blocks);
    const int rows = std::max(dim_ + size, kRobotSize + kCameraSize * wanted);
    Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(rows, rows);
    grown.topLeftCorner(dim_, dim_) = storage_.topLeftCorner(dim_, dim_);
    storage_.swap(grown);
  }
  const int offset = dim_;
  dim_ += size;
  // A removed clone may have left old values behind the end of P.
  storage_.block(offset, 0, size, dim_).setZero();
  storage_.block(0, offset, dim_, size).setZero();
  return offset;
}

int EkfState::AppendCamera(int cam, const Vec6& xyz_rpy) {
  if (FindCamera(cam) != nullptr) {
    throw std::invalid_argument("EKF: camera " + std::to_string(cam) + " is already in the map");
  }
  const int offset = AppendBlock(kCameraSize);
  index_of_cam_.emplace(cam, static_cast<int>(cameras_.size()));
  cameras_.push_back(EkfCamera{cam, offset, xyz_rpy, xyz_rpy, Mat6::Zero()});
  return offset;
}

const EkfRobotClone* EkfState::FindClone(int cam) const {
  for (const EkfRobotClone& clone : clones_) {
    if (clone.cam == cam) return &clone;
  }
  return nullptr;
}

int EkfState::AppendClone(int cam) {
  if (FindClone(cam) != nullptr) {
    throw std::invalid_argument("EKF: a robot pose is already held for camera " +
                                std::to_string(cam));
  }
  const int offset = AppendBlock(kCloneSize);
  clones_.push_back(EkfRobotClone{cam, offset, t_ns_, robot_});
  return offset;
}

void EkfState::RemoveClone(int cam) {
  const auto it = std::find_if(clones_.begin(), clones_.end(),
                               [cam](const EkfRobotClone& c) { return c.cam == cam; });
  if (it == clones_.end()) return;
  const int o = it->offset;
  const int tail = dim_ - o - kCloneSize;
  // Marginalizing a Gaussian drops its rows and columns. The moves go up and left, so the
  // blocks are copied out first (Eigen does not promise overlapping copies in place).
  if (tail > 0) {
    const Eigen::MatrixXd below = storage_.block(o + kCloneSize, 0, tail, dim_);
    storage_.block(o, 0, tail, dim_) = below;
    const Eigen::MatrixXd right = storage_.block(0, o + kCloneSize, dim_ - kCloneSize, tail);
    storage_.block(0, o, dim_ - kCloneSize, tail) = right;
  }
  dim_ -= kCloneSize;
  clones_.erase(it);
  for (EkfCamera& c : cameras_) {
    if (c.offset > o) c.offset -= kCloneSize;
  }
  for (EkfRobotClone& c : clones_) {
    if (c.offset > o) c.offset -= kCloneSize;
  }
}

}  // namespace camnet
