#include "camnet/pipeline/information_bound.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/chain_map_covariance.h"
#include "camnet/geometry/floor_chart.h"

namespace camnet {
namespace {

// The step (index into the smoother's steps) whose pose is the robot's at t_ns: the latest at
// or before it.
int StepAt(const std::vector<StampedPose2>& trajectory, std::int64_t t_ns) {
  const auto it =
      std::upper_bound(trajectory.begin(), trajectory.end(), t_ns,
                       [](std::int64_t t, const StampedPose2& pose) { return t < pose.t_ns; });
  if (it == trajectory.begin()) {
    throw std::invalid_argument("InformationBound: alignment time " + std::to_string(t_ns) +
                                " ns is before the start");
  }
  return static_cast<int>(std::prev(it) - trajectory.begin());
}

// The columns of [I_2, J p] (J the 90 degree turn): d(R(a) p + tau)/d(tau, a) at a = 0.
Eigen::Matrix<double, 2, 3> AlignmentJacobian(double x, double y) {
  Eigen::Matrix<double, 2, 3> A;
  A << 1.0, 0.0, -y, 0.0, 1.0, x;
  return A;
}

}  // namespace

CramerRaoBound InformationBound(NetworkSmoother& smoother,
                                const std::vector<std::int64_t>& alignment_times) {
  const auto start = std::chrono::steady_clock::now();
  const SmootherInformation info = smoother.Information();
  const int n = info.NumChainBlocks();
  const ChainMapCovariance covariance(info.information, 3, n);
  const int c0 = 3 * n;

  CramerRaoBound bound;
  bound.pixel_sigma_px = smoother.options().pixel_sigma_px;
  bound.corner_residual_rms_px = info.corner_residual_rms_px;
  bound.num_corner_residuals = info.num_corner_residuals;
  bound.num_odometry_residuals = info.num_odometry_residuals;
  bound.num_pose_residuals = info.num_pose_residuals;
  bound.num_variables = static_cast<int>(info.information.rows());

  const Eigen::MatrixXd& map = covariance.MapCovariance();
  for (const SmootherInformation::Camera& c : info.cameras) {
    CameraBound b;
    b.cam = c.cam;
    b.T_world_cam = smoother.CameraPose(c.cam);
    const int o = c.pose_column - c0;
    b.pose = map.block<6, 6>(o, o);
    const Mat6 A = FloorChartFromBoxPlus(b.T_world_cam);
    b.pose_floor = A * b.pose * A.transpose();
    if (c.intrinsics_column >= 0) {
      // Tangent entries are the free ones, in order: spread them into the 9 x 9.
      std::vector<int> free;
      for (int k = 0; k < kNumIntrinsics; ++k) {
        if (c.intrinsics_free[k]) free.push_back(k);
      }
      const int ok = c.intrinsics_column - c0;
      for (std::size_t a = 0; a < free.size(); ++a) {
        for (std::size_t d = 0; d < free.size(); ++d) {
          b.intrinsics(free[a], free[d]) = map(ok + a, ok + d);
        }
      }
      b.intrinsics_estimated = c.intrinsics_free;
    }
    bound.cameras.push_back(b);
  }
  std::sort(bound.cameras.begin(), bound.cameras.end(),
            [](const CameraBound& a, const CameraBound& b) { return a.cam < b.cam; });

  const std::vector<StampedPose2> trajectory = smoother.Trajectory();
  std::map<int, Mat3> node_marginal;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (!info.step_on_node[i]) continue;
    // Two steps share a time at the start (the start and a zero first record): keep the later.
    if (!bound.trajectory.empty() && bound.trajectory.back().t_ns == trajectory[i].t_ns) {
      bound.trajectory.pop_back();
    }
    const int node = info.step_nodes[i];
    const int block = info.ChainBlockOfNode(node);
    auto it = node_marginal.find(node);
    if (it == node_marginal.end()) {
      const Mat3 P = block < 0 ? Mat3::Zero() : Mat3(covariance.ChainMarginal(block));
      it = node_marginal.emplace(node, P).first;
    }
    bound.trajectory.push_back(RobotPoseBound{trajectory[i].t_ns, trajectory[i].pose, it->second});
  }

  if (!alignment_times.empty()) {
    // The alignment's correction g = (tau, a) minimizes sum_i |dp_i + A_i g|^2 over the
    // trajectory's positions: g = -M^-1 sum_i A_i^T dp_i, M = sum_i A_i^T A_i. A camera's
    // aligned position error is dp_c + A_c g (x, y) and dz_c.
    Mat3 M = Mat3::Zero();
    std::map<int, Eigen::Matrix<double, 3, 2>> node_weight;  // sum over the node's poses of A_i^T
    for (std::int64_t t : alignment_times) {
      const int i = StepAt(trajectory, t);
      if (!info.step_on_node[i]) {
        throw std::invalid_argument("InformationBound: the pose at " + std::to_string(t) +
                                    " ns lies between keyframes; the aligned bound needs every "
                                    "pose to be a variable (kEveryStep)");
      }
      const Eigen::Matrix<double, 2, 3> A =
          AlignmentJacobian(trajectory[i].pose.x, trajectory[i].pose.y);
      M += A.transpose() * A;
      auto [it, inserted] =
          node_weight.try_emplace(info.step_nodes[i], Eigen::Matrix<double, 3, 2>::Zero());
      it->second += A.transpose();
    }
    const Mat3 M_inv = M.inverse();
    const int num_cameras = static_cast<int>(info.cameras.size());
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(3 * num_cameras, info.information.rows());
    for (int k = 0; k < num_cameras; ++k) {
      const SmootherInformation::Camera& c = info.cameras[k];
      const Vec3 p = smoother.CameraPose(c.cam).translation();
      const Eigen::Matrix<double, 2, 3> A_c = AlignmentJacobian(p.x(), p.y());
      L.block<3, 3>(3 * k, c.pose_column).setIdentity();
      for (const auto& [node, weight] : node_weight) {
        const int block = info.ChainBlockOfNode(node);
        if (block < 0) continue;  // the gauge's pose: no error to align away
        L.block<2, 2>(3 * k, 3 * block) -= A_c * M_inv * weight;
      }
    }
    const Eigen::MatrixXd aligned = covariance.CovarianceOf(L);
    for (int k = 0; k < num_cameras; ++k) {
      for (CameraBound& b : bound.cameras) {
        if (b.cam != info.cameras[k].cam) continue;
        b.position_aligned = aligned.block<3, 3>(3 * k, 3 * k);
        b.has_position_aligned = true;
      }
    }
  }
  bound.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return bound;
}

}  // namespace camnet
