#include "estimation/smoother/smoother_covariance.h"

#include <ceres/manifold.h>

#include <memory>
#include <string>
#include <utility>

namespace camnet::smoother_internal {
namespace {

ceres::Covariance::Options CovarianceOptions(const SmootherOptions& options) {
  ceres::Covariance::Options covariance;
  switch (options.covariance_algorithm) {
    case SmootherCovarianceAlgorithm::kSparseCholesky:  // not a ceres::Covariance algorithm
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

bool UseCholesky(const SmootherOptions& options) {
  return options.covariance_algorithm == SmootherCovarianceAlgorithm::kSparseCholesky;
}

bool IsVariable(ceres::Problem& problem, const double* block) {
  return problem.HasParameterBlock(block) &&
         !problem.IsParameterBlockConstant(const_cast<double*>(block));
}

// The covariance of one pair of blocks as the callers want it: tangent, or (ambient) lifted
// through the manifold's PlusJacobian, which puts zeros at a subset manifold's fixed entries.
// Either backend; zero when a block is constant.
class Reader {
 public:
  Reader(ceres::Problem& problem, const BlockMarginals* cholesky, const ceres::Covariance* qr)
      : problem_(problem), cholesky_(cholesky), qr_(qr) {}

  Eigen::MatrixXd Tangent(const double* a, const double* b) const {
    const int na = problem_.ParameterBlockTangentSize(a);
    const int nb = problem_.ParameterBlockTangentSize(b);
    if (!IsVariable(problem_, a) || !IsVariable(problem_, b)) {
      return Eigen::MatrixXd::Zero(na, nb);
    }
    if (cholesky_ != nullptr) return cholesky_->TangentBlock(a, b);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(na, nb);
    qr_->GetCovarianceBlockInTangentSpace(a, b, block.data());
    return block;
  }

  Eigen::MatrixXd Ambient(const double* a) const {
    const Eigen::MatrixXd tangent = Tangent(a, a);
    const ceres::Manifold* manifold = problem_.GetManifold(a);
    if (manifold == nullptr) return tangent;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> plus(
        manifold->AmbientSize(), manifold->TangentSize());
    manifold->PlusJacobian(a, plus.data());
    return plus * tangent * plus.transpose();
  }

 private:
  ceres::Problem& problem_;
  const BlockMarginals* cholesky_;
  const ceres::Covariance* qr_;
};

const double* NodeBlock(SmootherGraph& graph, int node) { return graph.nodes.at(node).pose.data(); }
const double* CameraBlock(SmootherGraph& graph, int camera) {
  return graph.cameras.at(camera).pose.data();
}

// What a parameter block of the problem is, for a message: a robot node, a camera's pose or
// its intrinsics.
std::string DescribeBlock(SmootherGraph& graph, const double* block) {
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    if (graph.nodes[i].pose.data() == block) {
      return "robot node " + std::to_string(i) + " (t = " + std::to_string(graph.nodes[i].t_ns) +
             " ns)";
    }
  }
  for (const CameraRecord& camera : graph.cameras) {
    if (camera.pose.data() == block) return "camera " + std::to_string(camera.cam) + "'s pose";
    if (camera.model.params.data() == block) {
      return "camera " + std::to_string(camera.cam) + "'s intrinsics";
    }
  }
  return "a block of the problem";
}

// A failed factorization's message, with the block it stopped at when it knows it.
bool Fail(SmootherGraph& graph, const BlockMarginals& factored, std::string* message) {
  if (factored.FailedBlock() != nullptr) {
    *message += ", first dependent block in elimination order: " +
                DescribeBlock(graph, factored.FailedBlock());
  }
  return false;
}

Eigen::MatrixXd AssembleJoint(const Reader& reader, const std::vector<const double*>& blocks,
                              const std::vector<int>& sizes) {
  int n = 0;
  std::vector<int> offsets;
  for (int size : sizes) {
    offsets.push_back(n);
    n += size;
  }
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i; j < blocks.size(); ++j) {
      const Eigen::MatrixXd block = reader.Tangent(blocks[i], blocks[j]);
      joint.block(offsets[i], offsets[j], sizes[i], sizes[j]) = block;
      joint.block(offsets[j], offsets[i], sizes[j], sizes[i]) = block.transpose();
    }
  }
  return joint;
}

}  // namespace

bool ComputeMarginals(SmootherProblem& problem, SmootherGraph& graph, int robot_node,
                      const SmootherOptions& options, SmootherMarginals* marginals,
                      BlockMarginals* factored, std::string* message) {
  ceres::Problem& p = problem.problem();
  const double* robot = NodeBlock(graph, robot_node);
  std::unique_ptr<BlockMarginals> own_factor;
  std::unique_ptr<ceres::Covariance> qr;
  const BlockMarginals* cholesky = nullptr;
  if (UseCholesky(options)) {
    std::vector<const double*> blocks;
    for (std::size_t c = 0; c < graph.cameras.size(); ++c) {
      blocks.push_back(CameraBlock(graph, static_cast<int>(c)));
      if (problem.IntrinsicsInProblem(static_cast<int>(c))) {
        blocks.push_back(graph.cameras[c].model.params.data());
      }
    }
    if (IsVariable(p, robot)) blocks.push_back(robot);
    BlockMarginals* target = factored;
    if (target == nullptr) {
      own_factor = std::make_unique<BlockMarginals>();
      target = own_factor.get();
    }
    if (!target->Compute(p, blocks, message)) return Fail(graph, *target, message);
    cholesky = target;
  } else {
    std::vector<std::pair<const double*, const double*>> blocks;
    blocks.emplace_back(robot, robot);
    for (std::size_t c = 0; c < graph.cameras.size(); ++c) {
      const double* pose = CameraBlock(graph, static_cast<int>(c));
      blocks.emplace_back(pose, pose);
      blocks.emplace_back(robot, pose);
      if (problem.IntrinsicsInProblem(static_cast<int>(c))) {
        const double* k = graph.cameras[c].model.params.data();
        blocks.emplace_back(k, k);
      }
    }
    qr = std::make_unique<ceres::Covariance>(CovarianceOptions(options));
    if (!qr->Compute(blocks, &p)) {
      *message = "ceres::Covariance failed (rank-deficient Jacobian?)";
      return false;
    }
  }
  const Reader reader(p, cholesky, qr.get());
  marginals->robot = reader.Tangent(robot, robot);
  marginals->cameras.assign(graph.cameras.size(), Mat6::Zero());
  marginals->robot_camera.assign(graph.cameras.size(), Eigen::Matrix<double, 3, 6>::Zero());
  marginals->intrinsics.assign(graph.cameras.size(), IntrinsicsCovariance::Zero());
  for (std::size_t c = 0; c < graph.cameras.size(); ++c) {
    const double* pose = CameraBlock(graph, static_cast<int>(c));
    marginals->cameras[c] = reader.Tangent(pose, pose);
    marginals->robot_camera[c] = reader.Tangent(robot, pose);
    if (problem.IntrinsicsInProblem(static_cast<int>(c))) {
      marginals->intrinsics[c] = reader.Ambient(graph.cameras[c].model.params.data());
    }
  }
  return true;
}

// The parameter blocks of a joint covariance, nodes (3) first and then cameras (6), with
// their tangent sizes.
static void JointBlocks(SmootherGraph& graph, const std::vector<int>& nodes,
                        const std::vector<int>& cameras, std::vector<const double*>* blocks,
                        std::vector<int>* sizes) {
  for (int n : nodes) {
    blocks->push_back(NodeBlock(graph, n));
    sizes->push_back(3);
  }
  for (int c : cameras) {
    blocks->push_back(CameraBlock(graph, c));
    sizes->push_back(6);
  }
}

bool ComputeJointCovariance(SmootherProblem& problem, SmootherGraph& graph,
                            const std::vector<int>& nodes, const std::vector<int>& cameras,
                            const SmootherOptions& options, Eigen::MatrixXd* joint,
                            std::string* message) {
  ceres::Problem& p = problem.problem();
  std::vector<const double*> blocks;
  std::vector<int> sizes;
  JointBlocks(graph, nodes, cameras, &blocks, &sizes);
  std::vector<const double*> variables;
  for (const double* b : blocks) {
    if (IsVariable(p, b)) variables.push_back(b);
  }
  if (UseCholesky(options)) {
    BlockMarginals factored;
    if (!factored.Compute(p, variables, message)) return Fail(graph, factored, message);
    *joint = AssembleJoint(Reader(p, &factored, nullptr), blocks, sizes);
    return true;
  }
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    for (std::size_t j = i; j < variables.size(); ++j) {
      pairs.emplace_back(variables[i], variables[j]);
    }
  }
  ceres::Covariance qr(CovarianceOptions(options));
  if (!qr.Compute(pairs, &p)) {
    *message = "ceres::Covariance failed (rank-deficient Jacobian?)";
    return false;
  }
  *joint = AssembleJoint(Reader(p, nullptr, &qr), blocks, sizes);
  return true;
}

Eigen::MatrixXd JointCovarianceFrom(const BlockMarginals& factored, SmootherGraph& graph,
                                    const std::vector<int>& nodes,
                                    const std::vector<int>& cameras) {
  // A block that is not in the factorization is a constant one (the gauge node): zero rows.
  std::vector<const double*> blocks;
  std::vector<int> sizes;
  JointBlocks(graph, nodes, cameras, &blocks, &sizes);
  int n = 0;
  std::vector<int> offsets;
  for (int size : sizes) {
    offsets.push_back(n);
    n += size;
  }
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (!factored.Has(blocks[i])) continue;
    for (std::size_t j = i; j < blocks.size(); ++j) {
      if (!factored.Has(blocks[j])) continue;
      const Eigen::MatrixXd block = factored.TangentBlock(blocks[i], blocks[j]);
      joint.block(offsets[i], offsets[j], sizes[i], sizes[j]) = block;
      joint.block(offsets[j], offsets[i], sizes[j], sizes[i]) = block.transpose();
    }
  }
  return joint;
}

}  // namespace camnet::smoother_internal
