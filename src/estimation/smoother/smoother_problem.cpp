#include "estimation/smoother/smoother_problem.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/camera_robot_pose_factor.h"
#include "camnet/estimation/smoother/corner_reprojection_factor.h"
#include "camnet/estimation/smoother/pose2_between_factor.h"
#include "camnet/estimation/smoother/pose2_prior_factor.h"
#include "camnet/estimation/smoother/sqrt_information.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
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
  Extend();
}

SmootherProblem::~SmootherProblem() = default;

void SmootherProblem::Extend() {
  for (; nodes_added_ < graph_.nodes.size(); ++nodes_added_) {
    AddNode(static_cast<int>(nodes_added_));
  }
  for (; cameras_added_ < graph_.cameras.size(); ++cameras_added_) {
    AddCamera(static_cast<int>(cameras_added_));
  }
  for (; observations_added_ < graph_.observations.size(); ++observations_added_) {
    AddObservation(graph_.observations[observations_added_]);
  }
}

void SmootherProblem::AddPose2Block(RobotNode& node) {
  double* block = node.pose.data();
  if (problem_->HasParameterBlock(block)) return;
  problem_->AddParameterBlock(block, kPose2BlockSize, pose2_manifold_.get());
}

void SmootherProblem::AddPose3Block(CameraRecord& camera) {
  double* block = camera.pose.data();
  if (problem_->HasParameterBlock(block)) return;
  problem_->AddParameterBlock(block, kPose3BlockSize, pose3_manifold_.get());
}

void SmootherProblem::AddNode(int i) {
  RobotNode& node = graph_.nodes[i];
  AddPose2Block(node);
  if (i == 0) {
    // The gauge: the world frame is the first pose. Held constant when it is known exactly
    // (and, while solving, loosened: see Solve), otherwise pulled toward its prior.
    if (graph_.gauge_constant) {
      problem_->SetParameterBlockConstant(node.pose.data());
      problem_->AddResidualBlock(
          Pose2PriorFactor::Create(
              graph_.prior_mean,
              Vec3(1.0 / kLooseGaugeSigmaM, 1.0 / kLooseGaugeSigmaM, 1.0 / kLooseGaugeSigmaRad)
                  .asDiagonal()),
          nullptr, node.pose.data());
      loose_gauge_ = node.pose.data();
    } else {
      problem_->AddResidualBlock(
          Pose2PriorFactor::Create(graph_.prior_mean,
                                   SqrtInformationFromCovariance<3>(graph_.prior_covariance)),
          nullptr, node.pose.data());
    }
    return;
  }
  const double floor_m = options_.odometry_min_sigma_m * options_.odometry_min_sigma_m;
  const double floor_rad = options_.odometry_min_sigma_rad * options_.odometry_min_sigma_rad;
  const Mat3 covariance =
      node.increment_covariance + Mat3(Vec3(floor_m, floor_m, floor_rad).asDiagonal());
  RobotNode& previous = graph_.nodes[i - 1];
  AddPose2Block(previous);
  odometry_blocks_.push_back(problem_->AddResidualBlock(
      Pose2BetweenFactor::Create(node.increment, SqrtInformationFromCovariance<3>(covariance)),
      nullptr, previous.pose.data(), node.pose.data()));
  ++num_odometry_residuals_;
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

void SmootherProblem::AddCamera(int c) {
  CameraRecord& camera = graph_.cameras[c];
  AddPose3Block(camera);
  if (intrinsics_free_.size() <= static_cast<std::size_t>(c)) intrinsics_free_.resize(c + 1);
  if (kind_ != ProblemKind::kCorners) return;
  if (camera.lens >= 0) return;  // its corners use the lens owner's intrinsics block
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
    return;
  }
  intrinsics_free_[c] = true;
  if (!constant.empty()) {
    intrinsics_manifolds_.push_back(
        std::make_unique<ceres::SubsetManifold>(kNumIntrinsics, constant));
    problem_->SetManifold(intrinsics, intrinsics_manifolds_.back().get());
  }
  if (options_.intrinsics == SmootherIntrinsics::kFreeWithPrior) {
    problem_->AddResidualBlock(
        new IntrinsicsPriorFactor(camera.prior_mean, graph_.intrinsics_priors.at(camera.cam), free),
        nullptr, intrinsics);
  }
}

void SmootherProblem::AddObservation(const ObservationRecord& observation) {
  CameraRecord& camera = graph_.cameras[observation.camera];
  RobotNode& node = graph_.nodes[observation.node];
  AddPose3Block(camera);
  AddPose2Block(node);
  double* robot = node.pose.data();
  if (kind_ == ProblemKind::kCorners && !observation.corners.empty()) {
    const Mat2 corner_sqrt_information = Mat2::Identity() / options_.pixel_sigma_px;
    for (const CornerMeasurement& corner : observation.corners) {
      corner_blocks_.push_back(problem_->AddResidualBlock(
          CornerReprojectionFactor::Create(corner.p_robot, corner.uv, corner_sqrt_information),
          corner_loss_.get(), camera.pose.data(), robot,
          graph_.IntrinsicsBlock(observation.camera)));
      ++num_corner_residuals_;
    }
  } else {
    pose_blocks_.push_back(problem_->AddResidualBlock(
        CameraRobotPoseFactor::Create(observation.z.T_cam_robot, observation.sqrt_information),
        pose_loss_.get(), camera.pose.data(), robot));
    ++num_pose_residuals_;
  }
}

std::vector<double*> SmootherProblem::VariableBlocks() const {
  std::vector<double*> blocks;
  problem_->GetParameterBlocks(&blocks);
  blocks.erase(std::remove_if(blocks.begin(), blocks.end(),
                              [&](double* b) { return problem_->IsParameterBlockConstant(b); }),
               blocks.end());
  return blocks;
}

ceres::Solver::Summary SmootherProblem::Solve() {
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
  if (loose_gauge_ == nullptr) {
    ceres::Solve(solver, problem_.get(), &summary);
    return summary;
  }
  problem_->SetParameterBlockVariable(loose_gauge_);
  ceres::Solve(solver, problem_.get(), &summary);
  problem_->SetParameterBlockConstant(loose_gauge_);
  SnapGauge();
  return summary;
}

void SmootherProblem::SnapGauge() {
  // Every factor is invariant to a rigid motion of the whole map, so moving the answer by the
  // motion D that takes the first pose back to the world frame's definition changes no
  // residual, and gives the constant-gauge problem's answer.
  const Pose2 first = Pose2FromBlock(graph_.nodes.front().pose.data());
  const Pose2 D = Compose(graph_.prior_mean, Inverse(first));
  const Pose3 D3 = Lift(D);
  for (RobotNode& node : graph_.nodes) {
    if (!problem_->HasParameterBlock(node.pose.data())) continue;
    node.pose = ToBlock(Compose(D, Pose2FromBlock(node.pose.data())));
  }
  for (CameraRecord& camera : graph_.cameras) {
    if (!problem_->HasParameterBlock(camera.pose.data())) continue;
    camera.pose = ToBlock(Compose(D3, Pose3FromBlock(camera.pose.data())));
  }
  graph_.nodes.front().pose = ToBlock(graph_.prior_mean);
}

}  // namespace camnet::smoother_internal
