#include "camnet/eval/origin_frame.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "camnet/eval/nees.h"
#include "camnet/geometry/relative_position.h"

namespace camnet {

OriginFrameMetrics ComputeOriginFrameMetrics(const GroundTruth& truth, const MapEstimate& map,
                                             const Eigen::MatrixXd& joint, int origin_cam) {
  const int n = static_cast<int>(map.cameras.size());
  if (joint.rows() != 6 * n || joint.cols() != 6 * n) {
    throw std::invalid_argument("ComputeOriginFrameMetrics: joint covariance is " +
                                std::to_string(joint.rows()) + "x" + std::to_string(joint.cols()) +
                                ", the map has " + std::to_string(n) + " cameras");
  }
  int o = -1;
  for (int i = 0; i < n; ++i) {
    if (map.cameras[i].cam == origin_cam) o = i;
  }
  if (o < 0) {
    throw std::invalid_argument("ComputeOriginFrameMetrics: origin camera " +
                                std::to_string(origin_cam) + " is not in the map");
  }
  OriginFrameMetrics out;
  out.origin_cam = origin_cam;
  const CameraTruth* origin_truth = truth.FindCamera(origin_cam);
  const Pose3& T0 = map.cameras[o].T_world_cam;
  double area_sum = 0.0, squared_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k == o) continue;
    const CameraPoseEstimate& c = map.cameras[k];
    const CameraTruth* t = truth.FindCamera(c.cam);
    if (t == nullptr || origin_truth == nullptr) continue;
    const Vec3 delta = c.T_world_cam.translation() - T0.translation();
    const Eigen::Matrix<double, 3, 12> J = RelativePositionJacobian(delta);
    Eigen::Matrix<double, 12, 12> S;
    S.block<6, 6>(0, 0) = joint.block<6, 6>(6 * o, 6 * o);
    S.block<6, 6>(0, 6) = joint.block<6, 6>(6 * o, 6 * k);
    S.block<6, 6>(6, 0) = joint.block<6, 6>(6 * k, 6 * o);
    S.block<6, 6>(6, 6) = joint.block<6, 6>(6 * k, 6 * k);
    const Mat3 cov = J * S * J.transpose();
    OriginFrameCamera r;
    r.cam = c.cam;
    r.sigma3_area_m2 = EllipseArea3Sigma(cov);
    const Vec3 est = T0.linear().transpose() * delta;
    const Vec3 tru = origin_truth->T_world_cam.linear().transpose() *
                     (t->T_world_cam.translation() - origin_truth->T_world_cam.translation());
    r.position_error_m = (est - tru).norm();
    area_sum += r.sigma3_area_m2;
    squared_sum += r.position_error_m * r.position_error_m;
    out.cameras.push_back(r);
  }
  const double m = static_cast<double>(out.cameras.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.sigma3_area_m2_mean = out.cameras.empty() ? nan : area_sum / m;
  out.position_rmse_m = out.cameras.empty() ? nan : std::sqrt(squared_sum / m);
  return out;
}

}  // namespace camnet
