#pragma once
// Accuracy and consistency of a mapping run against ground truth, computed from the in-memory
// results (camnet/io/results.h), so experiments need no disk; `camnet eval` reads the files and
// calls the same functions.
//
// The world frame is fixed by the robot's first pose, which every estimator shares with the
// ground truth, and every metric is in it, with one exception each for the trajectory and the
// camera positions: the *_aligned_* values are taken after the planar rigid motion (SE(2), no
// scale) that best fits the estimated trajectory onto the truth (Horn/Umeyama, the ATE of Sturm
// et al., IROS 2012). The map's turn about the start is fixed only by the odometry before the
// first camera sighting, the same for every back-end; the aligned values leave that out.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "camnet/geometry/types.h"
#include "camnet/io/dataset.h"
#include "camnet/io/results.h"

namespace camnet {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct TrajectoryMetrics {
  int num_poses = 0;         // estimated poses compared (those inside the ground-truth span)
  double ate_rmse_m = kNaN;  // sqrt(mean |p_est - p_true|^2) over those poses
  double ate_max_m = kNaN;
  // The same after the SE(2) alignment: sqrt(mean |R p_est + t - p_true|^2), minimal over
  // (R, t). NaN with fewer than 2 poses.
  double ate_aligned_rmse_m = kNaN;
  // That alignment (R, t) as a pose: world-frame x, y of t and the angle of R.
  std::optional<Pose2> alignment;
  double final_position_error_m = kNaN;
  double final_heading_error_deg = kNaN;  // |wrap(theta_est - theta_true)| of the last pose
  double final_nees = kNaN;               // 3 dof, (x, y, theta)
  // The largest correction between consecutive poses: |p_k - p(pose_{k-1} o odometry)|, the
  // "jump" a filter makes when it sees a camera again; 0 for dead reckoning. NaN without
  // odometry.
  double max_jump_m = kNaN;
};

struct CameraMetrics {
  int cam = 0;
  Vec6 error = Vec6::Zero();  // BoxMinus(estimate, truth)
  double position_error_m = kNaN;
  double orientation_error_deg = kNaN;
  double nees = kNaN;  // 6 dof, box-plus tangent
  // The NEES of parts of the pose, each with its own marginal block: x, y (2 dof), z (1),
  // tilt = the world-frame rotation about x and y (2), yaw = about z (1). Which part an
  // inconsistency sits in says which noise source it follows (docs/smoother_network.md).
  double nees_xy = kNaN, nees_z = kNaN, nees_tilt = kNaN, nees_yaw = kNaN;
  // The NEES in the floor chart (CameraPoseFloorError against CameraCovarianceInFloorChart):
  // the same covariance, with the error read so that a turn of the map about a vertical axis is
  // linear. Its x, y part (2 dof) is the one that differs from nees_xy; z, tilt and yaw are the
  // same to first order.
  double nees_floor = kNaN;
  double nees_floor_xy = kNaN;
  double ellipse_area_3sigma_m2 = kNaN;
  Vec3 position_std_m = Vec3::Constant(kNaN);  // sqrt of the covariance diagonal
  Vec3 orientation_std_deg = Vec3::Constant(kNaN);
};

struct MapMetrics {
  std::string source;
  TrajectoryMetrics robot;
  std::vector<CameraMetrics> cameras;  // mapped cameras that have ground truth, ascending id
  std::vector<int> unmapped_cameras;   // in the ground truth but not in the estimate
  double camera_position_rmse_m = kNaN;
  // Camera positions moved by the trajectory's alignment (x, y turned and shifted, z kept).
  double camera_position_rmse_aligned_m = kNaN;
  double camera_position_max_m = kNaN;
  double camera_orientation_rmse_deg = kNaN;
  double camera_orientation_max_deg = kNaN;
  double camera_nees_mean = kNaN;            // mean over the mapped cameras
  double camera_nees_floor_mean = kNaN;      // the same in the floor chart
  double ellipse_area_3sigma_sum_m2 = kNaN;  // over the mapped cameras (0 when none)
};

struct InnovationStatistics {
  int num_observations = 0;
  int num_accepted = 0;
  int num_rejected = 0;
  double mean_chi2 = kNaN;           // over all observations with a chi2 (accepted or not)
  double mean_chi2_accepted = kNaN;  // 6 for a consistent filter
};

struct Evaluation {
  std::string dataset_name;
  MapMetrics estimate;
  std::optional<MapMetrics> dead_reckoning;
  InnovationStatistics innovations;
  // The cameras the run found moved, as it reported them (camera_moves.csv). The old identity
  // is scored against the ground truth (the pose before the move); the new one has none.
  std::vector<CameraMoveReport> camera_moves;
};

// Metrics of one map. Throws std::invalid_argument when the ground truth has no robot
// trajectory or the estimate's trajectory does not overlap it. `odometry` (the dataset's
// records) enables max_jump_m.
MapMetrics ComputeMapMetrics(const GroundTruth& truth, const MapEstimate& map,
                             const std::vector<OdometryRecord>* odometry = nullptr);

// The NEES of all of map's cameras at once, e^T P^-1 e with e the stacked CameraPoseError of
// map.cameras in order and P their joint covariance (6n x 6n in that order;
// Estimator::CamerasCovariance). Chi-square with 6n dof for a consistent estimator, whatever
// the correlation between the cameras, which the mean of the per-camera NEES cannot account
// for. NaN when a camera has no ground truth, the size of P is not 6n, or P is not positive
// definite. With `chart` kFloor, each camera's error is CameraPoseFloorError and P's blocks are
// taken into the floor chart (A_i P_ij A_j^T).
enum class PoseChart { kBoxPlus, kFloor };
double JointCameraNees(const GroundTruth& truth, const MapEstimate& map,
                       const Eigen::MatrixXd& joint_covariance,
                       PoseChart chart = PoseChart::kBoxPlus);

InnovationStatistics ComputeInnovationStatistics(const std::vector<InnovationRecord>& records);

// Everything `camnet eval` reports. Throws std::invalid_argument if the dataset has no ground
// truth.
Evaluation Evaluate(const Dataset& dataset, const MappingResults& results);

// The ground-truth robot pose at t_ns: exact at a recorded time, linearly interpolated
// (heading along the shorter arc) in between; nullopt outside the recorded span.
std::optional<Pose2> TruthAt(const std::vector<StampedPose2>& truth, std::int64_t t_ns);

}  // namespace camnet
