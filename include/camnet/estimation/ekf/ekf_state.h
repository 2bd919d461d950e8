#pragma once
// The EKF's state: the robot (x, y, theta) followed by every mapped camera's
// (x, y, z, roll, pitch, yaw) of T_world_cam, and their full covariance P.
//
// As in OpenVINS, the state owns its variables and a PRIVATE covariance: everyone may read it,
// only the filter's propagate / augment / update code (class Ekf) changes it. Each variable
// knows its offset and size in P, so an update works on the few blocks it touches.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

// One mapped camera: its id, where its 6 rows live in P, and its estimates.
struct EkfCamera {
  int cam = -1;
  int offset = 0;               // first row / column of this camera's block in P
  Vec6 xyz_rpy = Vec6::Zero();  // T_world_cam as (x, y, z, roll, pitch, yaw)
  // The estimate when the camera was added: where its measurement Jacobian is evaluated with
  // first-estimate Jacobians (EkfOptions::first_estimate_jacobians).
  Vec6 xyz_rpy_first_estimate = Vec6::Zero();
  // Covariance of the camera's constant calibration error as a rigid error of the camera frame,
  // (dt, dphi) with T_world_cam_true = T_world_cam * (Exp(dphi), dt) (SharedErrorModel::
  // kCameraBias): not part of P, added to the camera's reported covariance.
  Mat6 bias_covariance = Mat6::Zero();
};

// A copy of the robot pose at an earlier time (stochastic cloning), held until the camera it
// was taken for is placed from it. In P it is a 3-row block like the robot's; propagation does
// not move it, updates correct it through its cross-covariances.
struct EkfRobotClone {
  int cam = -1;    // the camera that will be placed from it
  int offset = 0;  // first row / column of its block in P
  std::int64_t t_ns = 0;
  Pose2 pose;
};

class EkfState {
 public:
  static constexpr int kRobotOffset = 0;
  static constexpr int kRobotSize = 3;
  static constexpr int kCameraSize = 6;
  static constexpr int kCloneSize = 3;

  // Throws std::invalid_argument unless the covariance is finite and symmetric.
  EkfState(const Pose2& T_world_robot, const Mat3& robot_covariance, std::int64_t t_ns);

  // Size of the state vector (3 + 6 * number of cameras + 3 * number of clones).
  int Dim() const { return dim_; }
  std::int64_t TimeNs() const { return t_ns_; }
  const Pose2& Robot() const { return robot_; }
  // The robot's estimate right after the latest propagation, before any update at that time:
  // the robot's linearization point with first-estimate Jacobians.
  const Pose2& RobotFirstEstimate() const { return robot_first_estimate_; }

  // Cameras in the order they were added (which is also their order in P).
  const std::vector<EkfCamera>& Cameras() const { return cameras_; }
  // The camera with this id, or nullptr if it is not mapped.
  const EkfCamera* FindCamera(int cam) const;
  // The camera with this id; throws std::invalid_argument if it is not mapped.
  const EkfCamera& Camera(int cam) const;

  // Robot clones waiting for their camera, in the order they were taken.
  const std::vector<EkfRobotClone>& Clones() const { return clones_; }
  // The clone held for this camera, or nullptr.
  const EkfRobotClone* FindClone(int cam) const;

  // The full Dim() x Dim() covariance (a view into the state's storage, valid until the next
  // change of the state).
  Eigen::Ref<const Eigen::MatrixXd> Covariance() const {
    return storage_.topLeftCorner(dim_, dim_);
  }
  // Marginal blocks in the state's own coordinates ((x, y, theta); xyz-rpy).
  Mat3 RobotCovariance() const;
  Mat6 CameraCovarianceXyzRpy(int cam) const;

 private:
  friend class Ekf;

  Eigen::Block<Eigen::MatrixXd> MutableCovariance() { return storage_.topLeftCorner(dim_, dim_); }
  // Appends a camera block (zero rows / columns in P) and returns its offset. Storage grows
  // geometrically, so adding n cameras copies O(n^2) entries in total, not O(n^3).
  int AppendCamera(int cam, const Vec6& xyz_rpy);
  // Appends a clone block (zero rows / columns in P) for camera cam and returns its offset.
  int AppendClone(int cam);
  // Removes camera cam's clone: its rows and columns leave P (marginalization), and every
  // block behind it moves up. O(Dim()^2), once per camera.
  void RemoveClone(int cam);
  // Grows P by `size` zero rows and columns; returns the first new row.
  int AppendBlock(int size);
  // Makes room for this many cameras without reallocating.
  void ReserveCameras(int num_cameras);

  Pose2 robot_;
  Pose2 robot_first_estimate_;
  std::int64_t t_ns_ = 0;
  std::vector<EkfCamera> cameras_;
  std::vector<EkfRobotClone> clones_;
  std::unordered_map<int, int> index_of_cam_;  // camera id -> index into cameras_
  int dim_ = kRobotSize;
  Eigen::MatrixXd storage_;  // capacity x capacity; P is its top-left Dim() x Dim() corner
};

}  // namespace camnet
