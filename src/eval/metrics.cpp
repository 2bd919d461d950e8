// Accuracy and consistency metrics of a mapping run (camnet/eval/metrics.h).

#include "camnet/eval/metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "camnet/eval/nees.h"
#include "camnet/geometry/floor_chart.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/so3.h"

namespace camnet {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double Rms(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / values.size());
}

double Max(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  return *std::max_element(values.begin(), values.end());
}

// Largest |p_k - p(pose_{k-1} o u)| where u composes the odometry records in (t_{k-1}, t_k].
double MaxJump(const std::vector<StampedPose2>& trajectory,
               const std::vector<OdometryRecord>& odometry) {
  double worst = 0.0;
  std::size_t j = 0;
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    while (j < odometry.size() && odometry[j].t_ns <= trajectory[k - 1].t_ns) ++j;
    Pose2 predicted = trajectory[k - 1].pose;
    while (j < odometry.size() && odometry[j].t_ns <= trajectory[k].t_ns) {
      predicted = Compose(predicted, odometry[j].increment);
      ++j;
    }
    worst = std::max(
        worst, std::hypot(trajectory[k].pose.x - predicted.x, trajectory[k].pose.y - predicted.y));
  }
  return worst;
}

TrajectoryMetrics ComputeTrajectoryMetrics(const std::vector<StampedPose2>& truth,
                                           const MapEstimate& map,
                                           const std::vector<OdometryRecord>* odometry) {
  TrajectoryMetrics m;
  std::vector<double> errors;
  errors.reserve(map.trajectory.size());
  std::vector<Vec2> estimated, true_positions;
  for (const StampedPose2& p : map.trajectory) {
    const std::optional<Pose2> t = TruthAt(truth, p.t_ns);
    if (!t) continue;
    errors.push_back(std::hypot(p.pose.x - t->x, p.pose.y - t->y));
    estimated.emplace_back(p.pose.x, p.pose.y);
    true_positions.emplace_back(t->x, t->y);
  }
  if (errors.empty()) {
    throw std::invalid_argument("ComputeMapMetrics: the " + map.source +
                                " trajectory does not overlap the ground truth in time");
  }
  m.num_poses = static_cast<int>(errors.size());
  m.ate_rmse_m = Rms(errors);
  m.ate_max_m = Max(errors);
  if (estimated.size() >= 2) {
    // Dynamic sizes: GCC 12 warns (falsely) inside Eigen::umeyama for a fixed 2 x N.
    const Eigen::Index n = static_cast<Eigen::Index>(estimated.size());
    Eigen::MatrixXd src(2, n), dst(2, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      src.col(i) = estimated[i];
      dst.col(i) = true_positions[i];
    }
    const Eigen::MatrixXd T = Eigen::umeyama(src, dst, /*with_scaling=*/false);
    const Eigen::MatrixXd moved = (T.topLeftCorner(2, 2) * src).colwise() + T.col(2).head(2);
    m.ate_aligned_rmse_m = std::sqrt((moved - dst).colwise().squaredNorm().mean());
    m.alignment = Pose2{T(0, 2), T(1, 2), std::atan2(T(1, 0), T(0, 0))};
  }
  if (const std::optional<Pose2> t = TruthAt(truth, map.final_robot.t_ns)) {
    const Vec3 e = RobotPoseError(map.final_robot.pose, *t);
    m.final_position_error_m = e.head<2>().norm();
    m.final_heading_error_deg = std::abs(e[2]) * kRadToDeg;
    m.final_nees = Nees(e, map.final_robot.covariance);
  }
  if (odometry != nullptr) m.max_jump_m = MaxJump(map.trajectory, *odometry);
  return m;
}

}  // namespace

std::optional<Pose2> TruthAt(const std::vector<StampedPose2>& truth, std::int64_t t_ns) {
  const auto after =
      std::lower_bound(truth.begin(), truth.end(), t_ns,
                       [](const StampedPose2& p, std::int64_t t) { return p.t_ns < t; });
  if (after == truth.end()) return std::nullopt;
  if (after->t_ns == t_ns) return after->pose;
  if (after == truth.begin()) return std::nullopt;
  const StampedPose2& before = *(after - 1);
  const double s =
      static_cast<double>(t_ns - before.t_ns) / static_cast<double>(after->t_ns - before.t_ns);
  return Pose2{before.pose.x + s * (after->pose.x - before.pose.x),
               before.pose.y + s * (after->pose.y - before.pose.y),
               WrapAngle(before.pose.theta + s * WrapAngle(after->pose.theta - before.pose.theta))};
}

MapMetrics ComputeMapMetrics(const GroundTruth& truth, const MapEstimate& map,
                             const std::vector<OdometryRecord>* odometry) {
  if (truth.robot.empty()) {
    throw std::invalid_argument("ComputeMapMetrics: the ground truth has no robot trajectory");
  }
  MapMetrics m;
  m.source = map.source;
  m.robot = ComputeTrajectoryMetrics(truth.robot, map, odometry);

  std::vector<double> position_errors;
  std::vector<double> aligned_position_errors;
  std::vector<double> orientation_errors;
  double nees_sum = 0.0;
  int nees_count = 0;
  double floor_nees_sum = 0.0;
  int floor_nees_count = 0;
  m.ellipse_area_3sigma_sum_m2 = 0.0;
  for (const CameraTruth& t : truth.cameras) {
    const CameraPoseEstimate* est = map.FindCamera(t.cam);
    if (est == nullptr) {
      m.unmapped_cameras.push_back(t.cam);
      continue;
    }
    CameraMetrics c;
    c.cam = t.cam;
    c.error = CameraPoseError(est->T_world_cam, t.T_world_cam);
    c.position_error_m = c.error.head<3>().norm();
    c.orientation_error_deg = c.error.tail<3>().norm() * kRadToDeg;
    c.nees = Nees(c.error, est->covariance);
    const auto part = [&](int first, int size) {
      return Nees(c.error.segment(first, size), est->covariance.block(first, first, size, size));
    };
    c.nees_xy = part(0, 2);
    c.nees_z = part(2, 1);
    c.nees_tilt = part(3, 2);
    c.nees_yaw = part(5, 1);
    const Vec6 floor_error = CameraPoseFloorError(est->T_world_cam, t.T_world_cam);
    const Mat6 floor_covariance = CameraCovarianceInFloorChart(est->T_world_cam, est->covariance);
    c.nees_floor = Nees(floor_error, floor_covariance);
    c.nees_floor_xy = Nees(floor_error.head<2>(), floor_covariance.topLeftCorner<2, 2>());
    c.ellipse_area_3sigma_m2 = EllipseArea3Sigma(est->covariance);
    c.position_std_m = est->covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    c.orientation_std_deg =
        est->covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt() * kRadToDeg;
    position_errors.push_back(c.position_error_m);
    if (m.robot.alignment) {
      const Vec3 moved = Lift(*m.robot.alignment) * est->T_world_cam.translation();
      aligned_position_errors.push_back((moved - t.T_world_cam.translation()).norm());
    }
    orientation_errors.push_back(c.orientation_error_deg);
    if (std::isfinite(c.nees)) {
      nees_sum += c.nees;
      ++nees_count;
    }
    if (std::isfinite(c.nees_floor)) {
      floor_nees_sum += c.nees_floor;
      ++floor_nees_count;
    }
    m.ellipse_area_3sigma_sum_m2 += c.ellipse_area_3sigma_m2;
    m.cameras.push_back(c);
  }
  m.camera_position_rmse_m = Rms(position_errors);
  m.camera_position_max_m = Max(position_errors);
  m.camera_position_rmse_aligned_m = Rms(aligned_position_errors);
  m.camera_orientation_rmse_deg = Rms(orientation_errors);
  m.camera_orientation_max_deg = Max(orientation_errors);
  if (nees_count > 0) m.camera_nees_mean = nees_sum / nees_count;
  if (floor_nees_count > 0) m.camera_nees_floor_mean = floor_nees_sum / floor_nees_count;
  return m;
}

double JointCameraNees(const GroundTruth& truth, const MapEstimate& map,
                       const Eigen::MatrixXd& joint_covariance, PoseChart chart) {
  const int n = static_cast<int>(map.cameras.size());
  if (n == 0 || joint_covariance.rows() != 6 * n || joint_covariance.cols() != 6 * n) return kNaN;
  Eigen::VectorXd error(6 * n);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(6 * n, 6 * n);
  for (int i = 0; i < n; ++i) {
    const CameraPoseEstimate& est = map.cameras[i];
    const CameraTruth* t = truth.FindCamera(est.cam);
    if (t == nullptr) return kNaN;
    if (chart == PoseChart::kFloor) {
      error.segment<6>(6 * i) = CameraPoseFloorError(est.T_world_cam, t->T_world_cam);
      A.block<6, 6>(6 * i, 6 * i) = FloorChartFromBoxPlus(est.T_world_cam);
    } else {
      error.segment<6>(6 * i) = CameraPoseError(est.T_world_cam, t->T_world_cam);
    }
  }
  if (chart == PoseChart::kBoxPlus) return Nees(error, joint_covariance);
  return Nees(error, A * joint_covariance * A.transpose());
}

InnovationStatistics ComputeInnovationStatistics(const std::vector<InnovationRecord>& records) {
  InnovationStatistics s;
  double sum = 0.0;
  double sum_accepted = 0.0;
  int n = 0;
  for (const InnovationRecord& r : records) {
    ++s.num_observations;
    (r.accepted ? s.num_accepted : s.num_rejected)++;
    if (std::isnan(r.chi2)) continue;
    sum += r.chi2;
    ++n;
    if (r.accepted) sum_accepted += r.chi2;
  }
  if (n > 0) s.mean_chi2 = sum / n;
  int n_accepted = 0;
  for (const InnovationRecord& r : records) n_accepted += r.accepted && !std::isnan(r.chi2);
  if (n_accepted > 0) s.mean_chi2_accepted = sum_accepted / n_accepted;
  return s;
}

Evaluation Evaluate(const Dataset& dataset, const MappingResults& results) {
  if (!dataset.groundtruth) {
    throw std::invalid_argument("Evaluate: dataset '" + dataset.name + "' has no ground truth");
  }
  Evaluation e;
  e.dataset_name = dataset.name;
  e.estimate = ComputeMapMetrics(*dataset.groundtruth, results.estimate, &dataset.odometry);
  if (results.dead_reckoning) {
    e.dead_reckoning =
        ComputeMapMetrics(*dataset.groundtruth, *results.dead_reckoning, &dataset.odometry);
  }
  e.innovations = ComputeInnovationStatistics(results.innovations);
  e.camera_moves = results.camera_moves;
  return e;
}

}  // namespace camnet
