#include "estimation/smoother/smoother_problem.h"

#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/camera_robot_pose_factor.h"
#include "camnet/estimation/smoother/corner_reprojection_factor.h"
#include "camnet/estimation/smoother/pose2_between_factor.h"
#include "camnet/estimation/smoother/pose2_prior_factor.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "estimation/smoother/smoother_intrinsics_prior.h"

namespace camnet::smoother_internal {
namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(SmootherLoss loss, double scale) {
  switch (loss) {
    case SmootherLoss::kNone:
      return nullptr;
    case SmootherLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case SmootherLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
  }
  return nullptr;
}

}  // namespace

SmootherProblem::SmootherProblem(SmootherGraph& graph, const SmootherOptions& options,
                                 ProblemKind kind)
    : graph_(graph),
      options_(options),
      kind_(kind),
      pose2_manifold_(NewPose2Manifold()),
      pose3_manifold_(NewPose3Manifold()),
      // The loss acts on the whitened residual (e / σ), so a pixel scale becomes scale / σ.
      corner_loss_(
          MakeLoss(options.corner_loss, options.corner_loss_scale_px / options.pixel_sigma_px)),
      pose_loss_(MakeLoss(options.pose_loss, options.pose_loss_scale)) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  intrinsics_free_.assign(graph_.cameras.size(), false);
  AddRobotNodes();
  AddCameras();
  AddObservations();
}

SmootherProblem::~SmootherProblem() = default;

void SmootherProblem::AddRobotNodes() {
  const Vec3 floor_variance(options_.odometry_min_sigma_m * options_.odometry_min_sigma_m,
                            options_.odometry_min_sigma_m * options_.odometry_min_sigma_m,
                            options_.odometry_min_sigma_rad * options_.odometry_min_sigma_rad);
  for (std::size_t i = 0; i < graph_.nodes.size(); ++i) {
    RobotNode& node = graph_.nodes[i];
    problem_->AddParameterBlock(node.pose.data(), kPose2BlockSize, pose2_manifold_.get());
    if (i == 0) continue;
    const Mat3 covariance = node.increment_covariance + Mat3(floor_variance.asDiagonal());
    problem_->AddResidualBlock(
        Pose2BetweenFactor::Create(node.increment, SqrtInformationFromCovariance<3>(covariance)),
        nullptr, graph_.nodes[i - 1].pose.data(), node.pose.data());
    ++num_odometry_residuals_;
  }
  // The gauge: the world frame is the first pose. Held constant when it is known exactly,
  // otherwise pulled toward its prior.
  double* first = graph_.nodes.front().pose.data();
  if (graph_.gauge_constant) {
    problem_->SetParameterBlockConstant(first);
  } else {
    problem_->AddResidualBlock(
        Pose2PriorFactor::Create(graph_.prior_mean,
                                 SqrtInformationFromCovariance<3>(graph_.prior_covariance)),
        nullptr, first);
  }
}

std::array<bool, kNumIntrinsics> SmootherProblem::FreeIntrinsics(const CameraRecord& camera) const {
  std::array<bool, kNumIntrinsics> free{};
  if (kind_ != ProblemKind::kCorners || options_.intrinsics == SmootherIntrinsics::kFixed) {
    return free;
  }
  free = options_.free_intrinsics;
  if (options_.intrinsics == SmootherIntrinsics::kFreeWithPrior) {
    const auto it = graph_.intrinsics_priors.find(camera.cam);
    if (it == graph_.intrinsics_priors.end()) {
      throw std::invalid_argument(
          "NetworkSmoother::Solve: camera " + std::to_string(camera.cam) +
          " has no intrinsics prior (SetIntrinsicsPrior) but options.intrinsics is "
          "kFreeWithPrior");
    }
    // What the calibration held fixed has no prior information: keep it fixed.
    for (int k = 0; k < kNumIntrinsics; ++k) free[k] = free[k] && it->second(k, k) > 0.0;
  }
  return free;
}

void SmootherProblem::AddCameras() {
  for (std::size_t c = 0; c < graph_.cameras.size(); ++c) {
    CameraRecord& camera = graph_.cameras[c];
    problem_->AddParameterBlock(camera.pose.data(), kPose3BlockSize, pose3_manifold_.get());
    if (kind_ != ProblemKind::kCorners) continue;
    if (!camera.has_model) {
      throw std::invalid_argument("NetworkSmoother: camera " + std::to_string(camera.cam) +
                                  " has no intrinsics, which corner mode needs");
    }
    double* intrinsics = camera.model.params.data();
    problem_->AddParameterBlock(intrinsics, kNumIntrinsics);
    const std::array<bool, kNumIntrinsics> free = FreeIntrinsics(camera);
    std::vector<int> constant;
    for (int k = 0; k < kNumIntrinsics; ++k) {
      if (!free[k]) constant.push_back(k);
    }
    if (static_cast<int>(constant.size()) == kNumIntrinsics) {
      problem_->SetParameterBlockConstant(intrinsics);
      continue;
    }
    intrinsics_free_[c] = true;
    if (!constant.empty()) {
      intrinsics_manifolds_.push_back(
          std::make_unique<ceres::SubsetManifold>(kNumIntrinsics, constant));
      problem_->SetManifold(intrinsics, intrinsics_manifolds_.back().get());
    }
    if (options_.intrinsics == SmootherIntrinsics::kFreeWithPrior) {
      problem_->AddResidualBlock(
          new IntrinsicsPriorFactor(camera.prior_mean, graph_.intrinsics_priors.at(camera.cam),
                                    free),
          nullptr, intrinsics);
    }
  }
}

void SmootherProblem::AddObservations() {
  const Mat2 corner_sqrt_information = Mat2::Identity() / options_.pixel_sigma_px;
  for (const ObservationRecord& observation : graph_.observations) {
    CameraRecord& camera = graph_.cameras[observation.camera];
    double* robot = graph_.nodes[observation.node].pose.data();
    if (kind_ == ProblemKind::kCorners && !observation.corners.empty()) {
      for (const CornerMeasurement& corner : observation.corners) {
        problem_->AddResidualBlock(
            CornerReprojectionFactor::Create(corner.p_robot, corner.uv, corner_sqrt_information),
            corner_loss_.get(), camera.pose.data(), robot, camera.model.params.data());
        ++num_corner_residuals_;
      }
    } else {
      problem_->AddResidualBlock(
          CameraRobotPoseFactor::Create(observation.z.T_cam_robot, observation.sqrt_information),
          pose_loss_.get(), camera.pose.data(), robot);
      ++num_pose_residuals_;
    }
  }
}

ceres::Solver::Summary SmootherProblem::Solve() const {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  switch (options_.linear_solver) {
    case SmootherLinearSolver::kSparseNormalCholesky:
      solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      break;
    case SmootherLinearSolver::kSparseSchur:
      solver.linear_solver_type = ceres::SPARSE_SCHUR;
      solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      break;
    case SmootherLinearSolver::kEigenSparseNormalCholesky:
      solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
      break;
  }
  solver.max_num_iterations = options_.max_iterations;
  solver.function_tolerance = options_.function_tolerance;
  solver.parameter_tolerance = options_.parameter_tolerance;
  solver.num_threads = options_.num_threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem_.get(), &summary);
  return summary;
}

}  // namespace camnet::smoother_internal
