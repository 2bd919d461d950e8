#pragma once
// Step 2 of CalibrateCamera: one Ceres problem over the intrinsics, the free distortion
// coefficients and one target pose per image, with every point of every patch (the target is
// rigid, so all of an image's patches share its pose). Internal to the calib module.

#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camnet/calib/calibration_data.h"
#include "camnet/calib/calibration_options.h"
#include "camnet/camera/camera_model.h"

namespace camnet::calib_internal {

class CalibrationRefinement {
 public:
  // Builds the problem from the start camera matrix K0 (distortion 0) and the per-image start
  // poses; images whose pose is nullopt stay out. `data` must outlive this object.
  CalibrationRefinement(const CalibrationData& data, const CalibrationOptions& options,
                        const Eigen::Matrix3d& K0,
                        const std::vector<std::optional<Eigen::Isometry3d>>& T_cam_target0);
  // The problem holds pointers into this object.
  CalibrationRefinement(const CalibrationRefinement&) = delete;
  CalibrationRefinement& operator=(const CalibrationRefinement&) = delete;

  // Levenberg-Marquardt; false (with message()) when Ceres gives no usable solution.
  bool Solve();

  // The unit-weight covariance (J^T J)^-1 of the intrinsics (9x9, zero rows and columns for
  // fixed parameters) at the solution, from ceres::Covariance; false when the Jacobian is rank
  // deficient.
  bool IntrinsicsCovariance(Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>* unit) const;

  const IntrinsicsVector& params() const { return params_; }
  Eigen::Isometry3d T_cam_target(std::size_t image) const;
  const std::vector<std::size_t>& used_images() const { return used_; }
  int num_points() const { return num_points_; }
  int num_free_intrinsics() const { return num_free_; }
  double final_cost() const { return final_cost_; }  // Ceres' robustified 1/2 sum rho(r^2)
  int iterations() const { return iterations_; }
  const std::string& message() const { return message_; }

 private:
  using PoseBlock = std::array<double, 7>;

  IntrinsicsVector params_ = IntrinsicsVector::Zero();
  std::vector<PoseBlock> poses_;  // one per input image; sized once so pointers stay valid
  std::vector<std::size_t> used_;
  int num_points_ = 0;
  int num_free_ = 0;
  double final_cost_ = 0.0;
  int iterations_ = 0;
  int max_iterations_ = 0;
  std::string message_;
  std::unique_ptr<ceres::Problem> problem_;
};

}  // namespace camnet::calib_internal
