#pragma once
// The Cramér–Rao bound of a simulated run (`camnet crlb`, pipeline/cramer_rao.h): the inverse of
// the Fisher information of the whole smoother problem at the ground truth, read out as the
// blocks an accuracy study needs. No unbiased estimator of the same data has a smaller error
// covariance than these. Derivation, assumptions and measured numbers: docs/accuracy.md.
//
// On disk (WriteCramerRaoBound):
//
//   <dir>/crlb.yaml   summary and every camera: pose bound (6x6, box-plus tangent and floor
//                     chart), the aligned position bound, intrinsics bound (9x9)
//   <dir>/crlb.json   the same, plus the robot pose bound at every odometry time
//
// Covariance conventions are those of results.h: box-plus tangent (dt, dphi), order
// x y z rx ry rz, rotation in rad; the floor chart of geometry/floor_chart.h at the true pose;
// robot (x, y, theta); intrinsics in [fx fy cx cy k1 k2 p1 p2 k3] order, zero rows and columns
// for the entries the estimators hold fixed.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

using IntrinsicsMatrix = Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>;

struct CameraBound {
  int cam = 0;
  Pose3 T_world_cam = Pose3::Identity();  // the true pose the information is evaluated at
  Mat6 pose = Mat6::Zero();               // box-plus tangent
  Mat6 pose_floor = Mat6::Zero();         // the floor chart at T_world_cam
  // The position error after the SE(2) alignment of the trajectory onto the truth (the
  // aligned metrics of eval/metrics.h), to first order; zero when not computed.
  Mat3 position_aligned = Mat3::Zero();
  bool has_position_aligned = false;
  IntrinsicsMatrix intrinsics = IntrinsicsMatrix::Zero();
  std::array<bool, kNumIntrinsics> intrinsics_estimated{};
};

struct RobotPoseBound {
  std::int64_t t_ns = 0;
  Pose2 pose;                      // the true pose
  Mat3 covariance = Mat3::Zero();  // (x, y, theta); zero at the pose that fixes the gauge
};

struct CramerRaoBound {
  std::string dataset_name;
  double pixel_sigma_px = 0.0;  // the corner noise the bound assumes
  // The corners' pixel error at the truth, RMS over every coordinate: the noise the data carry.
  double corner_residual_rms_px = 0.0;
  int num_corner_residuals = 0;
  int num_odometry_residuals = 0;
  int num_pose_residuals = 0;
  int num_variables = 0;
  std::vector<CameraBound> cameras;        // ascending id
  std::vector<RobotPoseBound> trajectory;  // every odometry time
  double seconds = 0.0;                    // information + selected inverse

  // The camera with this id, or nullptr.
  const CameraBound* FindCamera(int cam) const;
};

// Creates `dir` and writes crlb.yaml and crlb.json. Throws std::runtime_error on I/O failure.
void WriteCramerRaoBound(const std::filesystem::path& dir, const CramerRaoBound& bound);

}  // namespace camnet
