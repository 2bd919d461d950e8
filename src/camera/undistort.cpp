// Inverse of the distortion: Newton's method on D(xy) = xy_distorted with a backtracking line
// search. OpenCV's undistortPoints uses a fixed-point iteration that stops after 5 steps by
// default and leaves ~1e-3 px of error under moderate distortion; the EKF and the calibration
// need the exact inverse, so we iterate to machine precision and fail loudly otherwise.

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

#include "camnet/camera/camera_model.h"

namespace camnet {
namespace {

constexpr int kMaxIterations = 100;
constexpr int kMaxBacktracks = 30;
// Stop early once the reprojection error is far below anything a detector can see.
constexpr double kTargetErrorPx = 1e-12;
// Accept the solution if the reprojection error is below this; otherwise the map is not
// invertible here (beyond the fold of a strong radial polynomial) and we throw.
constexpr double kAcceptErrorPx = 1e-9;

[[noreturn]] void ThrowNotConverged(const Eigen::Vector2d& uv, double error_px, const char* why) {
  std::ostringstream msg;
  msg.precision(17);
  msg << "CameraModel::UndistortToNormalized: no inverse for pixel (" << uv.x() << ", " << uv.y()
      << "): " << why << " (reprojection error " << error_px << " px)";
  throw std::runtime_error(msg.str());
}

}  // namespace

Eigen::Vector2d CameraModel::UndistortToNormalized(const Eigen::Vector2d& uv) const {
  if (!uv.allFinite())
    ThrowNotConverged(uv, std::numeric_limits<double>::quiet_NaN(), "not finite");
  const Eigen::Vector2d focal(fx(), fy());
  const Eigen::Vector2d target((uv.x() - cx()) / fx(), (uv.y() - cy()) / fy());
  // Residual measured in pixels so the tolerances mean the same for every focal length.
  auto error_px = [&](const Eigen::Vector2d& xy, Eigen::Matrix2d* J) {
    return (focal.asDiagonal() * (DistortNormalized(xy, J) - target)).norm();
  };

  // Distortion is a perturbation of the identity near the centre, so the distorted coordinates
  // are the natural first guess.
  Eigen::Vector2d xy = target;
  Eigen::Matrix2d J;
  double error = error_px(xy, &J);
  for (int iter = 0; iter < kMaxIterations && error > kTargetErrorPx; ++iter) {
    const Eigen::Vector2d residual = DistortNormalized(xy) - target;
    const double det = J.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-12) {
      ThrowNotConverged(uv, error, "distortion Jacobian is singular");
    }
    const Eigen::Vector2d step = -J.inverse() * residual;
    // Backtrack so a step across the fold of the radial polynomial cannot throw us onto the
    // wrong branch; full Newton steps are taken near the solution.
    double scale = 1.0;
    bool improved = false;
    for (int b = 0; b < kMaxBacktracks; ++b, scale *= 0.5) {
      const Eigen::Vector2d candidate = xy + scale * step;
      Eigen::Matrix2d J_candidate;
      const double candidate_error = error_px(candidate, &J_candidate);
      if (candidate_error < error) {
        xy = candidate;
        J = J_candidate;
        error = candidate_error;
        improved = true;
        break;
      }
    }
    // No decrease: we are at the floating-point floor (or stuck); the check below decides.
    if (!improved) break;
  }
  if (!(error <= kAcceptErrorPx)) ThrowNotConverged(uv, error, "Newton iteration did not converge");
  return xy;
}

Eigen::Vector3d CameraModel::Unproject(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xy = UndistortToNormalized(uv);
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0);
}

}  // namespace camnet
