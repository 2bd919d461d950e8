#pragma once
// Initial poses for a pose graph, so that Levenberg-Marquardt starts in the basin of the
// global optimum (pose-graph objectives have local minima from rotations).
//
// Every initializer keeps the anchor vertex where it is (its file estimate, or the identity
// placeholder when the file has no VERTEX lines) and overwrites every other vertex. The anchor
// is the lowest FIX id, or the lowest id when nothing is fixed. Both throw
// std::invalid_argument when the graph has no vertex or is not connected (naming a vertex the
// anchor cannot reach), or when an edge names a missing vertex.

#include "camnet/core/pose_graph.h"
#include "camnet/estimation/smoother/pose_graph_options.h"

namespace camnet {

int PoseGraphAnchor(const PoseGraph2d& graph);
int PoseGraphAnchor(const PoseGraph3d& graph);

// Chordal relaxation (Carlone et al., ICRA 2015, "Initialization techniques for 3D SLAM"):
//   1. min Σ w_ij ‖R_i R̃_ij − R_j‖²_F over unconstrained d×d matrices, anchor fixed: a sparse
//      linear least-squares problem (it splits into d independent problems, one per matrix
//      row, sharing one normal matrix); w_ij is the edge's rotation information on the angle;
//   2. project every R_i onto SO(d) (SVD);
//   3. min Σ ‖t_j − t_i − R_i t̃_ij‖²_W over the translations given those rotations, W the
//      edge's translation information rotated into the world frame.
// Exact on noise-free graphs. `convention` decides the weights as in the optimizer.
void InitializeChordal(PoseGraph2d* graph, G2oInformationConvention convention);
void InitializeChordal(PoseGraph3d* graph, G2oInformationConvention convention);

// Dead reckoning: T_j = T_i · T̃_ij along a spanning tree grown from the anchor that takes an
// edge between consecutive ids (odometry) before any other (0-1 breadth-first search).
void InitializeOdometry(PoseGraph2d* graph);
void InitializeOdometry(PoseGraph3d* graph);

}  // namespace camnet
