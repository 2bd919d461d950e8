#include "camnet/estimation/smoother/pose_graph_objective.h"

#include <Eigen/LU>
#include <stdexcept>
#include <string>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"

namespace camnet {
namespace {

template <typename Graph>
const auto& PoseOf(const Graph& graph, int id) {
  const auto it = graph.poses.find(id);
  if (it == graph.poses.end()) {
    throw std::invalid_argument("pose graph: an edge names vertex " + std::to_string(id) +
                                ", which the graph does not hold");
  }
  return it->second;
}

Mat2 Rotation2(double theta) { return Eigen::Rotation2Dd(theta).toRotationMatrix(); }

}  // namespace

Mat3 FactorInformation(const PoseGraph2dEdge& edge, G2oInformationConvention convention) {
  if (convention == G2oInformationConvention::kAsGiven) return edge.information;
  // g2o's translation error is R(θ̃)ᵀ times the factor's: Λ = J Λ_g2o Jᵀ, J = diag(R(θ̃), 1).
  Mat3 J = Mat3::Identity();
  J.topLeftCorner<2, 2>() = Rotation2(edge.T_from_to.theta);
  return J * edge.information * J.transpose();
}

Mat6 FactorInformation(const PoseGraph3dEdge& edge, G2oInformationConvention convention) {
  if (convention == G2oInformationConvention::kAsGiven) return edge.information;
  // g2o's rotation error vec(q) is half the factor's Log: Λ = D Λ_g2o D, D = diag(1,1,1,½,½,½).
  Vec6 d;
  d << 1.0, 1.0, 1.0, 0.5, 0.5, 0.5;
  return d.asDiagonal() * edge.information * d.asDiagonal();
}

double HalfChi2(const PoseGraph2d& graph, G2oInformationConvention convention) {
  double sum = 0.0;
  for (const PoseGraph2dEdge& edge : graph.edges) {
    const Pose2 i_j = Between(PoseOf(graph, edge.from), PoseOf(graph, edge.to));
    const Vec3 e(i_j.x - edge.T_from_to.x, i_j.y - edge.T_from_to.y,
                 WrapAngle(i_j.theta - edge.T_from_to.theta));
    sum += e.dot(FactorInformation(edge, convention) * e);
  }
  return 0.5 * sum;
}

double HalfChi2(const PoseGraph3d& graph, G2oInformationConvention convention) {
  double sum = 0.0;
  for (const PoseGraph3dEdge& edge : graph.edges) {
    const Pose3 err =
        Compose(Inverse(edge.T_from_to), Between(PoseOf(graph, edge.from), PoseOf(graph, edge.to)));
    Vec6 e;
    e << err.translation(), LogSO3(err.linear());
    sum += e.dot(FactorInformation(edge, convention) * e);
  }
  return 0.5 * sum;
}

double SeSyncObjective(const PoseGraph2d& graph) {
  double f = 0.0;
  for (const PoseGraph2dEdge& edge : graph.edges) {
    const Pose2& a = PoseOf(graph, edge.from);
    const Pose2& b = PoseOf(graph, edge.to);
    const double tau = 2.0 / edge.information.topLeftCorner<2, 2>().inverse().trace();
    const double kappa = edge.information(2, 2);
    const Mat2 R_i = Rotation2(a.theta);
    const Vec2 dt = Vec2(b.x - a.x, b.y - a.y) - R_i * Vec2(edge.T_from_to.x, edge.T_from_to.y);
    f += kappa * (Rotation2(b.theta) - R_i * Rotation2(edge.T_from_to.theta)).squaredNorm() +
         tau * dt.squaredNorm();
  }
  return f;
}

double SeSyncObjective(const PoseGraph3d& graph) {
  double f = 0.0;
  for (const PoseGraph3dEdge& edge : graph.edges) {
    const Pose3& a = PoseOf(graph, edge.from);
    const Pose3& b = PoseOf(graph, edge.to);
    const double tau = 3.0 / edge.information.topLeftCorner<3, 3>().inverse().trace();
    const double kappa = 3.0 / (2.0 * edge.information.bottomRightCorner<3, 3>().inverse().trace());
    const Vec3 dt = b.translation() - a.translation() - a.linear() * edge.T_from_to.translation();
    f += kappa * (b.linear() - a.linear() * edge.T_from_to.linear()).squaredNorm() +
         tau * dt.squaredNorm();
  }
  return f;
}

}  // namespace camnet
