#include "estimation/smoother/smoother_chordal.h"

#include <stdexcept>

#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/estimation/smoother/pose_graph_initialization.h"
#include "camnet/geometry/pose3.h"

namespace camnet::smoother_internal {
namespace {

// The directions the floor holds (z, roll, pitch) for the chordal weights only: stiff next to
// any odometry noise, so the lifted robot stays level.
constexpr double kFloorInformation = 1e6;

Mat6 BlockRotation(const Mat3& R) {
  Mat6 D = Mat6::Zero();
  D.topLeftCorner<3, 3>() = R;
  D.bottomRightCorner<3, 3>() = R;
  return D;
}

}  // namespace

bool InitializeChordal(SmootherGraph* graph, const SmootherOptions& options) {
  if (graph->cameras.empty()) return false;
  const int num_nodes = static_cast<int>(graph->nodes.size());
  PoseGraph3d g;
  for (int i = 0; i < num_nodes; ++i) {
    g.poses[i] = Lift(Pose2FromBlock(graph->nodes[i].pose.data()));
  }
  for (std::size_t c = 0; c < graph->cameras.size(); ++c) {
    g.poses[num_nodes + static_cast<int>(c)] = Pose3FromBlock(graph->cameras[c].pose.data());
  }
  g.fixed.insert(0);
  const double floor_m = options.odometry_min_sigma_m * options.odometry_min_sigma_m;
  const double floor_rad = options.odometry_min_sigma_rad * options.odometry_min_sigma_rad;
  for (int i = 1; i < num_nodes; ++i) {
    const RobotNode& node = graph->nodes[i];
    // The SE(2) factor's information on (x, y, θ), its translation error in frame i; the SE(3)
    // edge's translation error is R̃ᵀ times it (pose3_between_factor.h).
    const Mat3 covariance =
        node.increment_covariance + Mat3(Vec3(floor_m, floor_m, floor_rad).asDiagonal());
    const Mat3 planar = covariance.inverse();
    Mat6 information = Mat6::Zero();
    const int map[3] = {0, 1, 5};  // x, y, θ → x, y, rz
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) information(map[a], map[b]) = planar(a, b);
    }
    information(2, 2) = information(3, 3) = information(4, 4) = kFloorInformation;
    const Mat6 D = BlockRotation(Lift(node.increment).linear().transpose());
    PoseGraph3dEdge edge;
    edge.from = i - 1;
    edge.to = i;
    edge.T_from_to = Lift(node.increment);
    edge.information = D * information * D.transpose();
    g.edges.push_back(edge);
  }
  for (const ObservationRecord& observation : graph->observations) {
    // Camera → robot with the measurement T_cam_robot. Its box-plus error e = z ⊟ h and the
    // SE(3) edge's error e' of z⁻¹ h satisfy e' = −diag(R_zᵀ, R_zᵀ) e (to first order).
    PoseGraph3dEdge edge;
    edge.from = num_nodes + observation.camera;
    edge.to = observation.node;
    edge.T_from_to = observation.z.T_cam_robot;
    const Mat6 D = BlockRotation(observation.z.T_cam_robot.linear().transpose());
    const Mat6 information =
        observation.sqrt_information.transpose() * observation.sqrt_information;
    edge.information = D * information * D.transpose();
    g.edges.push_back(edge);
  }
  try {
    camnet::InitializeChordal(&g, G2oInformationConvention::kAsGiven);
  } catch (const std::invalid_argument&) {
    return false;  // not connected: the recorded start stays
  }
  for (int i = 1; i < num_nodes; ++i) {
    graph->nodes[i].pose = ToBlock(ProjectToPose2(g.poses.at(i)));
  }
  for (std::size_t c = 0; c < graph->cameras.size(); ++c) {
    graph->cameras[c].pose = ToBlock(g.poses.at(num_nodes + static_cast<int>(c)));
  }
  return true;
}

}  // namespace camnet::smoother_internal
