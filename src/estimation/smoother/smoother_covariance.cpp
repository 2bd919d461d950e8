#include "estimation/smoother/smoother_covariance.h"

#include <utility>

namespace camnet::smoother_internal {
namespace {

ceres::Covariance::Options CovarianceOptions(const SmootherOptions& options) {
  ceres::Covariance::Options covariance;
  switch (options.covariance_algorithm) {
    case SmootherCovarianceAlgorithm::kSparseQrSuiteSparse:
      covariance.algorithm_type = ceres::SPARSE_QR;
      covariance.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      break;
    case SmootherCovarianceAlgorithm::kSparseQrEigen:
      covariance.algorithm_type = ceres::SPARSE_QR;
      covariance.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
      break;
    case SmootherCovarianceAlgorithm::kDenseSvd:
      covariance.algorithm_type = ceres::DENSE_SVD;
      break;
  }
  covariance.num_threads = options.num_threads;
  // The robust loss down-weights outlying corners in the solve; the covariance should weigh
  // them the same way.
  covariance.apply_loss_function = true;
  return covariance;
}

}  // namespace

bool ComputeMarginals(SmootherProblem& problem, SmootherGraph& graph, int robot_node,
                      const SmootherOptions& options, SmootherMarginals* marginals,
                      std::string* message) {
  double* robot = graph.nodes.at(robot_node).pose.data();
  std::vector<std::pair<const double*, const double*>> blocks;
  blocks.emplace_back(robot, robot);
  for (std::size_t c = 0; c < graph.cameras.size(); ++c) {
    const double* pose = graph.cameras[c].pose.data();
    blocks.emplace_back(pose, pose);
    blocks.emplace_back(robot, pose);
    if (problem.IntrinsicsInProblem(static_cast<int>(c))) {
      const double* k = graph.cameras[c].model.params.data();
      blocks.emplace_back(k, k);
    }
  }
  ceres::Covariance covariance(CovarianceOptions(options));
  if (!covariance.Compute(blocks, &problem.problem())) {
    *message = "ceres::Covariance failed (rank-deficient Jacobian?)";
    return false;
  }
  // Ceres fills row-major arrays.
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  using RowMat6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  using RowMat36 = Eigen::Matrix<double, 3, 6, Eigen::RowMajor>;
  using RowMat9 = Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics, Eigen::RowMajor>;
  RowMat3 rr;
  covariance.GetCovarianceBlockInTangentSpace(robot, robot, rr.data());
  marginals->robot = rr;
  marginals->cameras.assign(graph.cameras.size(), Mat6::Zero());
  marginals->robot_camera.assign(graph.cameras.size(), Eigen::Matrix<double, 3, 6>::Zero());
  marginals->intrinsics.assign(graph.cameras.size(), IntrinsicsCovariance::Zero());
  for (std::size_t c = 0; c < graph.cameras.size(); ++c) {
    const double* pose = graph.cameras[c].pose.data();
    RowMat6 cc;
    covariance.GetCovarianceBlockInTangentSpace(pose, pose, cc.data());
    marginals->cameras[c] = cc;
    RowMat36 rc;
    covariance.GetCovarianceBlockInTangentSpace(robot, pose, rc.data());
    marginals->robot_camera[c] = rc;
    if (problem.IntrinsicsInProblem(static_cast<int>(c))) {
      // The ambient 9x9: the subset manifold's lift puts zeros at the fixed entries.
      const double* k = graph.cameras[c].model.params.data();
      RowMat9 kk;
      covariance.GetCovarianceBlock(k, k, kk.data());
      marginals->intrinsics[c] = kk;
    }
  }
  return true;
}

bool ComputeCamerasCovariance(SmootherProblem& problem, SmootherGraph& graph,
                              const std::vector<int>& cameras, const SmootherOptions& options,
                              Eigen::MatrixXd* joint, std::string* message) {
  const int n = static_cast<int>(cameras.size());
  std::vector<const double*> poses;
  for (int c : cameras) poses.push_back(graph.cameras.at(c).pose.data());
  std::vector<std::pair<const double*, const double*>> blocks;
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) blocks.emplace_back(poses[i], poses[j]);
  }
  ceres::Covariance covariance(CovarianceOptions(options));
  if (!covariance.Compute(blocks, &problem.problem())) {
    *message = "ceres::Covariance failed (rank-deficient Jacobian?)";
    return false;
  }
  joint->setZero(6 * n, 6 * n);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      Eigen::Matrix<double, 6, 6, Eigen::RowMajor> block;
      covariance.GetCovarianceBlockInTangentSpace(poses[i], poses[j], block.data());
      joint->block<6, 6>(6 * i, 6 * j) = block;
      joint->block<6, 6>(6 * j, 6 * i) = block.transpose();
    }
  }
  return true;
}

bool ComputeRobotMarginals(SmootherProblem& problem, SmootherGraph& graph,
                           const std::vector<int>& nodes, const SmootherOptions& options,
                           std::vector<Mat3>* marginals, std::string* message) {
  std::vector<std::pair<const double*, const double*>> blocks;
  for (int n : nodes) {
    const double* pose = graph.nodes.at(n).pose.data();
    blocks.emplace_back(pose, pose);
  }
  ceres::Covariance covariance(CovarianceOptions(options));
  if (!covariance.Compute(blocks, &problem.problem())) {
    *message = "ceres::Covariance failed (rank-deficient Jacobian?)";
    return false;
  }
  marginals->clear();
  for (int n : nodes) {
    const double* pose = graph.nodes.at(n).pose.data();
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> rr;
    covariance.GetCovarianceBlockInTangentSpace(pose, pose, rr.data());
    marginals->push_back(rr);
  }
  return true;
}

}  // namespace camnet::smoother_internal
