#include "camnet/odometry/odometry_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace camnet {
namespace {

void CheckCoefficient(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(std::string("OdometryNoise: ") + name +
                                " must be finite and >= 0, got " + std::to_string(value));
  }
}

// d(dx, dy, dtheta)/d(n_r, n_d, n_drift) at zero noise; columns in that order.
Eigen::Matrix3d NoiseJacobian(double dtheta, double d) {
  const double c = std::cos(dtheta);
  const double s = std::sin(dtheta);
  Eigen::Matrix3d J;
  J << -d * s, c, 0.0,  //
      d * c, s, 0.0,    //
      1.0, 0.0, 1.0;
  return J;
}

}  // namespace

void OdometryNoise::Validate() const {
  CheckCoefficient(k_d, "k_d");
  CheckCoefficient(k_r, "k_r");
  CheckCoefficient(k_drift, "k_drift");
}

OdometryModel::OdometryModel(OdometryNoise noise) : noise_(noise) { noise_.Validate(); }

Pose2 IncrementFromTurnAndDistance(double dtheta, double d) {
  return Pose2{d * std::cos(dtheta), d * std::sin(dtheta), WrapAngle(dtheta)};
}

void TurnAndDistanceFromIncrement(const Pose2& increment, double* dtheta, double* d) {
  *dtheta = increment.theta;
  // The translation's component along the new heading: exact for increments
  // of the rotate-then-translate form, and signed so reversing stays a reverse.
  *d = increment.x * std::cos(increment.theta) + increment.y * std::sin(increment.theta);
}

Eigen::Matrix3d OdometryModel::IncrementCovariance(const Pose2& increment) const {
  double dtheta = 0.0;
  double d = 0.0;
  TurnAndDistanceFromIncrement(increment, &dtheta, &d);
  const Eigen::Vector3d variances(noise_.k_r * std::abs(dtheta), noise_.k_d * std::abs(d),
                                  noise_.k_drift * std::abs(d));
  const Eigen::Matrix3d J = NoiseJacobian(dtheta, d);
  return J * variances.asDiagonal() * J.transpose();
}

Pose2 OdometryModel::Sample(const Pose2& true_increment, std::mt19937_64& rng) const {
  double dtheta = 0.0;
  double d = 0.0;
  TurnAndDistanceFromIncrement(true_increment, &dtheta, &d);
  // Always three draws in a fixed order, so the random stream (and hence every
  // later draw) does not depend on which steps happen to be pure turns.
  std::normal_distribution<double> unit(0.0, 1.0);
  const double n_r = unit(rng) * std::sqrt(noise_.k_r * std::abs(dtheta));
  const double n_d = unit(rng) * std::sqrt(noise_.k_d * std::abs(d));
  const double n_drift = unit(rng) * std::sqrt(noise_.k_drift * std::abs(d));
  const double turn = dtheta + n_r;
  const double dist = d + n_d;
  return Pose2{dist * std::cos(turn), dist * std::sin(turn), WrapAngle(turn + n_drift)};
}

}  // namespace camnet
