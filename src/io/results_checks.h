#pragma once
// Consistency checks shared by the results writers (which throw std::invalid_argument) and
// readers (which turn the message into a ConfigError at the offending place).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <string>

#include "camnet/io/results.h"

namespace camnet::results_checks {

// Symmetry and positive semi-definiteness are checked relative to the largest entry: the
// products that map covariances between tangents are symmetric only to rounding.
inline constexpr double kCovarianceTolerance = 1e-9;

// "" when C is a finite, symmetric, positive semi-definite covariance; otherwise what is wrong.
template <int N>
std::string CovarianceProblem(const Eigen::Matrix<double, N, N>& C) {
  if (!C.allFinite()) return "covariance has a non-finite entry";
  const double scale = C.cwiseAbs().maxCoeff();
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > kCovarianceTolerance * scale) {
    return "covariance is not symmetric";
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(0.5 * (C + C.transpose()),
                                                                       Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() < -kCovarianceTolerance * scale) {
    return "covariance is not positive semi-definite (smallest eigenvalue " +
           std::to_string(eig.eigenvalues().minCoeff()) + ")";
  }
  return "";
}

// Throws std::invalid_argument("<where>: ...") unless `map` can be written and read back:
// a non-empty trajectory with strictly increasing times, final_robot at the last trajectory
// time, valid covariances and rigid camera poses, camera ids ascending and unique.
void CheckMapEstimate(const MapEstimate& map, const std::string& where);

}  // namespace camnet::results_checks
