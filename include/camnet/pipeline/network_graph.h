#pragma once
// The camera-network graph of a run, exported as a g2o SE(3) pose graph (docs/design.md, Data) so
// that other tools (g2o, SE-Sync, Ceres' pose_graph_3d example, `camnet posegraph`) can read it:
//
//   vertices 0 .. N-1   the robot poses of the results' trajectory, in time order, lifted to
//                       SE(3) on the floor (z = 0, roll = pitch = 0)
//   vertices N + i      the i-th mapped camera of the results (ascending camera id)
//   EDGE_SE3:QUAT k-1 k the odometry increment of record k, information from the odometry
//                       model's covariance (floored, as the smoother does, for steps the model
//                       gives no noise in some direction); the out-of-plane directions
//                       (z, roll, pitch) get a stiff information: the robot drives on the floor
//   EDGE_SE3:QUAT N+i k the relative-pose measurement T_cam_robot of camera i at pose k, with
//                       the calibrator's covariance C_w
//   FIX 0               the first pose fixes the world frame
//
// Every information matrix is on g2o's own error (t, vec(q)) of T̃⁻¹ T_i⁻¹ T_j, converted from
// camnet's box-plus covariances (G2oInformationFromBoxPlus), so the graph's g2o χ² equals
// camnet's Mahalanobis distances to first order.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "camnet/core/relative_pose_measurement.h"
#include "camnet/io/dataset.h"
#include "camnet/io/g2o.h"
#include "camnet/io/results.h"
#include "camnet/odometry/odometry_model.h"

namespace camnet {

// Standard deviations given to the directions the floor constrains (m and rad).
inline constexpr double kFloorSigmaZ = 1e-3;
inline constexpr double kFloorSigmaTilt = 1e-3;

// The information, on g2o's error of an EDGE_SE3:QUAT with measurement T, of a measurement
// whose covariance C is in camnet's box-plus tangent (T ⊞ ξ = (t + δt, Exp(δφ) R)): with
// J = diag(Rᵀ, ½ Rᵀ), Λ = (J C Jᵀ)⁻¹. Throws std::invalid_argument unless C is positive definite.
Mat6 G2oInformationFromBoxPlus(const Pose3& T, const Mat6& C);

// The graph described above. `estimate.trajectory` must hold one pose per odometry record
// (MappingPipeline::Filter's output does). Each measurement is attached to the pose of the last
// odometry record at or before it, as the pipeline fuses it; measurements of cameras the
// estimate does not hold (not mapped) are left out. Throws std::invalid_argument for a
// trajectory that does not match the odometry or a measurement before the first record.
PoseGraph3d CameraNetworkGraph(const MapEstimate& estimate,
                               const std::vector<OdometryRecord>& odometry,
                               const OdometryModel& odometry_model,
                               const std::vector<RelativePoseMeasurement>& measurements);

// CameraNetworkGraph of a run of `dataset` (its odometry and noise model), written to `path`.
void WriteNetworkGraph(const std::filesystem::path& path, const MapEstimate& estimate,
                       const Dataset& dataset,
                       const std::vector<RelativePoseMeasurement>& measurements);

}  // namespace camnet
