#include "camnet/geometry/relative_position.h"

#include "camnet/geometry/so3.h"

namespace camnet {

Eigen::Matrix<double, 3, 12> RelativePositionJacobian(const Vec3& delta) {
  Eigen::Matrix<double, 3, 12> J = Eigen::Matrix<double, 3, 12>::Zero();
  J.block<3, 3>(0, 0) = -Mat3::Identity();
  J.block<3, 3>(0, 3) = Hat(delta);
  J.block<3, 3>(0, 6) = Mat3::Identity();
  return J;
}

}  // namespace camnet
