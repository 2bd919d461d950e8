#include "calibration_refinement.h"

#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/solver.h>

#include <algorithm>

#include "reprojection_residual.h"

namespace camnet::calib_internal {

CalibrationRefinement::CalibrationRefinement(
    const CalibrationData& data, const CalibrationOptions& options, const Eigen::Matrix3d& K0,
    const std::vector<std::optional<Eigen::Isometry3d>>& T_cam_target0)
    : poses_(data.images.size()),
      max_iterations_(options.max_iterations),
      problem_(std::make_unique<ceres::Problem>()) {
  params_[kIndexFx] = K0(0, 0);
  params_[kIndexFy] = K0(1, 1);
  params_[kIndexCx] = K0(0, 2);
  params_[kIndexCy] = K0(1, 2);
  problem_->AddParameterBlock(params_.data(), kNumIntrinsics);
  std::vector<int> fixed;
  for (int i = 0; i < 5; ++i) {
    if (!options.free_distortion[i]) fixed.push_back(kIndexK1 + i);
  }
  num_free_ = kNumIntrinsics - static_cast<int>(fixed.size());
  if (!fixed.empty()) {
    problem_->SetManifold(params_.data(), new ceres::SubsetManifold(kNumIntrinsics, fixed));
  }
  // One loss object for all residuals: the problem deletes it once.
  ceres::LossFunction* loss =
      options.huber_scale_px > 0.0 ? new ceres::HuberLoss(options.huber_scale_px) : nullptr;
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    if (!T_cam_target0[i]) continue;
    const Eigen::Matrix<double, 7, 1> block = PoseToBlock(*T_cam_target0[i]);
    std::copy(block.data(), block.data() + 7, poses_[i].begin());
    problem_->AddParameterBlock(poses_[i].data(), kPoseBlockSize, new PoseManifold());
    for (const PatchView& patch : data.images[i].patches) {
      for (std::size_t k = 0; k < patch.size(); ++k) {
        problem_->AddResidualBlock(
            TargetPointReprojection::Create(patch.points_target[k], patch.pixels[k]), loss,
            params_.data(), poses_[i].data());
        ++num_points_;
      }
    }
    used_.push_back(i);
  }
  if (loss != nullptr && num_points_ == 0) delete loss;
}

bool CalibrationRefinement::Solve() {
  ceres::Solver::Options solver_options;
  // Each residual touches the intrinsics and one pose: eliminating the poses leaves a 9x9
  // dense system.
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = max_iterations_;
  solver_options.function_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, problem_.get(), &summary);
  iterations_ = static_cast<int>(summary.iterations.size());
  final_cost_ = summary.final_cost;
  message_ = summary.message;
  return summary.IsSolutionUsable();
}

bool CalibrationRefinement::IntrinsicsCovariance(
    Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>* unit) const {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  // Eigen's sparse QR, not SuiteSparse's: SuiteSparse's goes through the system BLAS (ATLAS on
  // Debian), whose last bits depend on where its buffers happen to lie, so two calibrations of
  // the same images in one process could differ at 1e-16 (and so every measurement after).
  // The problem is small (9 intrinsics and 6 per image); Eigen's QR is as fast here.
  options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {params_.data(), params_.data()}};
  if (!covariance.Compute(blocks, problem_.get())) return false;
  // Row-major output; the block is symmetric, so the layout does not matter.
  return covariance.GetCovarianceBlock(params_.data(), params_.data(), unit->data());
}

Eigen::Isometry3d CalibrationRefinement::T_cam_target(std::size_t image) const {
  return BlockToPose(poses_.at(image).data());
}

}  // namespace camnet::calib_internal
