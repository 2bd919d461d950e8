#pragma once
// A start the corner problem can evaluate. Ceres refuses to begin when any residual fails at
// the start ("Residual and Jacobian evaluation failed"), and a corner fails when it lies behind
// the camera that saw it: the robot pose of that observation is wrong by about the camera's
// distance. A start can be that wrong after dead reckoning (SmootherInitialization::kOdometry),
// a given start (SetInitialEstimate), or a pose-graph warm start that did not converge.
//
// The rule: a node with a corner that cannot be evaluated is re-placed where one of the cameras
// that saw it puts it, T_world_robot = T_world_cam · T_cam_robot of that detection (its 6-DOF
// PnP measurement, projected onto the floor). The first of its observations (in record order)
// under which every corner of the node can be evaluated is taken; with none, the node stays
// (and the solve reports Ceres' refusal), as does a constant gauge's first pose.

#include "estimation/smoother/smoother_graph.h"

namespace camnet::smoother_internal {

// Re-places every node with a corner that cannot be evaluated (see above). Returns how many
// nodes were moved.
int PlaceNodesWhereCornersEvaluate(SmootherGraph* graph);

}  // namespace camnet::smoother_internal
