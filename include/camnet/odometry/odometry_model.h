#pragma once
// Wheel odometry of a robot that moves by "rotate, then translate" steps
// (docs/design.md, Models). One step turns by dtheta and then drives d along the new
// heading; the increment is stored as the SE(2) pose (dx, dy, dtheta) of the
// new robot frame in the previous one: dx = d cos(dtheta), dy = d sin(dtheta).
//
// Noise. With nominal (dtheta, d) and independent
//   n_r ~ N(0, k_r |dtheta|),  n_d ~ N(0, k_d |d|),  n_drift ~ N(0, k_drift |d|)
// the measured step is the turn dtheta' = dtheta + n_r, the distance
// d' = d + n_d, and the increment (d' cos dtheta', d' sin dtheta',
// dtheta' + n_drift). Because every variance is linear in the motion, the
// heading and along-track variances of a leg do not depend on how it is split
// into steps.

#include <Eigen/Core>
#include <random>

#include "camnet/geometry/pose2.h"

namespace camnet {

// Variances grow linearly with the motion. Defaults are placeholders of the
// right size (the paper gives no numbers).
struct OdometryNoise {
  double k_d = 4.0e-4;       // m^2 per m of travel (sigma 2 cm after 1 m)
  double k_r = 7.76e-4;      // rad^2 per rad turned (sigma 2 deg after 90 deg)
  double k_drift = 3.05e-4;  // rad^2 of heading per m of travel (sigma 1 deg after 1 m)

  // Throws std::invalid_argument naming the coefficient that is negative or non-finite.
  void Validate() const;
  // Every coefficient times `factor` (noise sweeps: 2x the variances, 2x the noise power).
  OdometryNoise Scaled(double factor) const {
    return {k_d * factor, k_r * factor, k_drift * factor};
  }
};

class OdometryModel {
 public:
  // Throws std::invalid_argument if the noise is invalid.
  explicit OdometryModel(OdometryNoise noise);

  // Covariance (3x3, order dx, dy, dtheta) of a measured increment given the
  // nominal one: J diag(k_r|dtheta|, k_d|d|, k_drift|d|) J^T with
  // J = d(dx, dy, dtheta)/d(n_r, n_d, n_drift) at zero noise. The nominal
  // (dtheta, d) are recovered from the increment; a step that drives
  // backwards (dx < 0 with |dtheta| small) is read as d < 0.
  // The matrix is singular by construction for a straight step (no turn, so
  // no lateral noise: rank 2) and zero for a zero increment (the robot standing
  // still): a consumer that inverts it must add a floor or drop those
  // directions.
  Eigen::Matrix3d IncrementCovariance(const Pose2& increment) const;

  // A noisy measured increment drawn from the model.
  Pose2 Sample(const Pose2& true_increment, std::mt19937_64& rng) const;

  const OdometryNoise& noise() const { return noise_; }

 private:
  OdometryNoise noise_;
};

// The rotate-then-translate increment (d cos dtheta, d sin dtheta, dtheta).
Pose2 IncrementFromTurnAndDistance(double dtheta, double d);
// The (dtheta, d) of an increment: inverse of IncrementFromTurnAndDistance.
// A pure translation with dx < 0 gives d < 0 rather than a 180 deg turn.
void TurnAndDistanceFromIncrement(const Pose2& increment, double* dtheta, double* d);

}  // namespace camnet
