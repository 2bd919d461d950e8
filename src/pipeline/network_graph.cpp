// The camera-network graph of a run in g2o form (camnet/pipeline/network_graph.h).

#include "camnet/pipeline/network_graph.h"

#include <Eigen/Cholesky>
#include <map>
#include <stdexcept>
#include <string>

#include "camnet/geometry/pose2.h"

namespace camnet {
namespace {

// The odometry floors of SmootherOptions (1e-4 m, 1e-4 rad, 1 sigma): a step the model gives
// no noise in some direction (an in-place turn, a straight drive, a stop) keeps a finite
// information there.
constexpr double kOdometryMinVariance = 1e-8;

}  // namespace

Mat6 G2oInformationFromBoxPlus(const Pose3& T, const Mat6& C) {
  Mat6 J = Mat6::Zero();
  J.topLeftCorner<3, 3>() = T.linear().transpose();
  J.bottomRightCorner<3, 3>() = 0.5 * T.linear().transpose();
  const Mat6 C_g2o = J * C * J.transpose();
  const Eigen::LLT<Mat6> llt(0.5 * (C_g2o + C_g2o.transpose()));
  if (!C.allFinite() || llt.info() != Eigen::Success) {
    throw std::invalid_argument("G2oInformationFromBoxPlus: covariance is not positive definite");
  }
  Mat6 information = llt.solve(Mat6::Identity());
  return 0.5 * (information + information.transpose());
}

PoseGraph3d CameraNetworkGraph(const MapEstimate& estimate,
                               const std::vector<OdometryRecord>& odometry,
                               const OdometryModel& odometry_model,
                               const std::vector<RelativePoseMeasurement>& measurements) {
  const auto& trajectory = estimate.trajectory;
  if (trajectory.size() != odometry.size() || trajectory.empty()) {
    throw std::invalid_argument("CameraNetworkGraph: the trajectory has " +
                                std::to_string(trajectory.size()) + " poses for " +
                                std::to_string(odometry.size()) + " odometry records");
  }
  PoseGraph3d graph;
  std::map<std::int64_t, int> vertex_at;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    if (trajectory[k].t_ns != odometry[k].t_ns) {
      throw std::invalid_argument("CameraNetworkGraph: trajectory pose " + std::to_string(k) +
                                  " is not at odometry record " + std::to_string(k) + "'s time");
    }
    graph.poses[static_cast<int>(k)] = Lift(trajectory[k].pose);
    vertex_at[trajectory[k].t_ns] = static_cast<int>(k);
  }
  const int num_robot = static_cast<int>(trajectory.size());
  std::map<int, int> camera_vertex;
  for (std::size_t i = 0; i < estimate.cameras.size(); ++i) {
    const int id = num_robot + static_cast<int>(i);
    camera_vertex[estimate.cameras[i].cam] = id;
    graph.poses[id] = estimate.cameras[i].T_world_cam;
  }
  graph.fixed.insert(0);

  for (std::size_t k = 1; k < odometry.size(); ++k) {
    const Pose2& increment = odometry[k].increment;
    const Mat3 Q = odometry_model.IncrementCovariance(increment);
    Mat6 C = Mat6::Zero();
    const int rows[3] = {0, 1, 5};  // x, y, rotation about z in the box-plus tangent
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) C(rows[a], rows[b]) = Q(a, b);
    }
    for (int a : rows) C(a, a) += kOdometryMinVariance;
    C(2, 2) = kFloorSigmaZ * kFloorSigmaZ;
    C(3, 3) = C(4, 4) = kFloorSigmaTilt * kFloorSigmaTilt;
    PoseGraph3dEdge edge;
    edge.from = static_cast<int>(k - 1);
    edge.to = static_cast<int>(k);
    edge.T_from_to = Lift(increment);
    edge.information = G2oInformationFromBoxPlus(edge.T_from_to, C);
    graph.edges.push_back(edge);
  }
  for (const RelativePoseMeasurement& z : measurements) {
    const auto cam = camera_vertex.find(z.cam);
    if (cam == camera_vertex.end()) continue;  // a camera the back-end did not map
    // The pose the pipeline fused it with: the last odometry record at or before it.
    auto robot = vertex_at.upper_bound(z.t_ns);
    if (robot == vertex_at.begin()) {
      throw std::invalid_argument("CameraNetworkGraph: measurement of camera " +
                                  std::to_string(z.cam) + " at t_ns " + std::to_string(z.t_ns) +
                                  " is before the first odometry record");
    }
    --robot;
    PoseGraph3dEdge edge;
    edge.from = cam->second;
    edge.to = robot->second;
    edge.T_from_to = z.T_cam_robot;
    edge.information = G2oInformationFromBoxPlus(z.T_cam_robot, z.covariance);
    graph.edges.push_back(edge);
  }
  return graph;
}

void WriteNetworkGraph(const std::filesystem::path& path, const MapEstimate& estimate,
                       const Dataset& dataset,
                       const std::vector<RelativePoseMeasurement>& measurements) {
  WriteG2o(CameraNetworkGraph(estimate, dataset.odometry, OdometryModel(dataset.odometry_noise),
                              measurements),
           path);
}

}  // namespace camnet
