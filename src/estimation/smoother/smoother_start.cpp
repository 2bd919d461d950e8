#include "estimation/smoother/smoother_start.h"

#include <vector>

#include "camnet/estimation/smoother/corner_reprojection_factor.h"
#include "camnet/estimation/smoother/parameter_blocks.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"

namespace camnet::smoother_internal {
namespace {

// Whether every corner of the observation can be evaluated with the node at `robot` (the
// corner factor's own evaluation: the weighting does not matter for that).
bool CornersEvaluate(SmootherGraph& graph, const ObservationRecord& observation,
                     const double* robot) {
  const double* camera = graph.cameras[observation.camera].pose.data();
  const double* intrinsics = graph.IntrinsicsBlock(observation.camera);
  for (const CornerMeasurement& corner : observation.corners) {
    const CornerReprojectionFactor factor(corner.p_robot, corner.uv, Mat2::Identity());
    double residual[CornerReprojectionFactor::kResidualSize];
    if (!factor.EvaluateWithJacobians(camera, robot, intrinsics, residual, nullptr, nullptr,
                                      nullptr)) {
      return false;
    }
  }
  return true;
}

}  // namespace

int PlaceNodesWhereCornersEvaluate(SmootherGraph* graph) {
  std::vector<std::vector<int>> observations_of(graph->nodes.size());
  for (std::size_t k = 0; k < graph->observations.size(); ++k) {
    const ObservationRecord& observation = graph->observations[k];
    if (!observation.corners.empty())
      observations_of[observation.node].push_back(static_cast<int>(k));
  }
  auto all_evaluate = [&](int node, const double* robot) {
    for (int k : observations_of[node]) {
      if (!CornersEvaluate(*graph, graph->observations[k], robot)) return false;
    }
    return true;
  };
  int moved = 0;
  // A constant gauge's first pose is the world frame's definition: it stays.
  for (std::size_t n = graph->gauge_constant ? 1 : 0; n < graph->nodes.size(); ++n) {
    const int node = static_cast<int>(n);
    RobotNode& record = graph->nodes[n];
    if (observations_of[n].empty() || all_evaluate(node, record.pose.data())) continue;
    for (int k : observations_of[n]) {
      const ObservationRecord& observation = graph->observations[k];
      const Pose3 T_world_cam = Pose3FromBlock(graph->cameras[observation.camera].pose.data());
      const Pose2Block placed =
          ToBlock(ProjectToPose2(Compose(T_world_cam, observation.z.T_cam_robot)));
      if (all_evaluate(node, placed.data())) {
        record.pose = placed;
        ++moved;
        break;
      }
    }
  }
  return moved;
}

}  // namespace camnet::smoother_internal
