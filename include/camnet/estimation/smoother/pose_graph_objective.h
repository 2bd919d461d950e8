#pragma once
// What the pose-graph optimizer minimizes, and how the public benchmarks score a solution.
//
// ½χ² = ½ Σ eᵀΛe over the edges, with the factors' errors (Pose2BetweenFactor,
// Pose3BetweenFactor) and Λ = FactorInformation(edge, convention): exactly Ceres' final cost.
// Evaluated here with the geometry module (Between, Log), independently of the Ceres code.
//
// SE-Sync's objective (Rosen et al., IJRR 2019; data/posegraph/README.txt), no factor ½:
//   f = Σ κ ‖R_j − R_i R̃_ij‖²_F + τ ‖t_j − t_i − R_i t̃_ij‖²
//   SE(2): τ = 2 / tr(I_tt⁻¹), κ = I_θθ;  SE(3): τ = 3 / tr(I_tt⁻¹), κ = 3 / (2 tr(I_rr⁻¹)),
// with I the information exactly as the file gives it. For small errors ‖ΔR‖²_F ≈ 2θ², so in
// 2-D f weights rotation twice as much as χ², and in 3-D f ≈ χ² under kAsGiven.

#include "camnet/core/pose_graph.h"
#include "camnet/estimation/smoother/pose_graph_options.h"
#include "camnet/geometry/types.h"

namespace camnet {

// The information of the factor's error e for this edge (see G2oInformationConvention).
Mat3 FactorInformation(const PoseGraph2dEdge& edge, G2oInformationConvention convention);
Mat6 FactorInformation(const PoseGraph3dEdge& edge, G2oInformationConvention convention);

// ½ Σ eᵀΛe at the graph's current poses. Throws std::invalid_argument if an edge names a
// vertex the graph does not hold.
double HalfChi2(const PoseGraph2d& graph, G2oInformationConvention convention);
double HalfChi2(const PoseGraph3d& graph, G2oInformationConvention convention);

// SE-Sync's f at the graph's current poses (same precondition).
double SeSyncObjective(const PoseGraph2d& graph);
double SeSyncObjective(const PoseGraph3d& graph);

}  // namespace camnet
