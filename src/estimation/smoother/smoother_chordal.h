#pragma once
// A start for the first solve (and for a re-solve that places a new camera, which can close a
// loop) that does not depend on where dead reckoning drifted: the chordal relaxation
// (pose_graph_initialization.h) of the camera-network pose graph of the recorded run. Every
// robot node (lifted to SE(3) on the floor) and every camera is a vertex; every odometry factor
// and every camera-robot measurement (T_cam_robot with its covariance) an edge; node 0 is the
// anchor. Rotations are found for all vertices at once by linear least squares and projected
// onto SO(3), then the translations given them; nodes are projected back onto the floor.
//
// Why: on a long first lap the robot's heading drifts by tens of degrees before it sees the
// first camera again (σ_θ² = k_drift·d: 24° σ after 570 m at the default noise), and
// Levenberg-Marquardt from that start closes the loop only in small steps: at 100 cameras
// (1.7 km) it stopped at its 100-iteration cap in both the pose-graph stage and the corner
// stage, 40 m from the truth (docs/performance.md, "Iterations").

#include "camnet/estimation/smoother/smoother_options.h"
#include "estimation/smoother/smoother_graph.h"

namespace camnet::smoother_internal {

// Overwrites every node but node 0 and every camera with the chordal estimate. Returns false
// (leaving the graph untouched) when the graph is not connected or has no camera.
bool InitializeChordal(SmootherGraph* graph, const SmootherOptions& options);

}  // namespace camnet::smoother_internal
