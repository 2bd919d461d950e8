#include "camnet/calib/camera_calibrator.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "calibration_initializer.h"
#include "calibration_refinement.h"

namespace camnet {
namespace {

using calib_internal::CalibrationRefinement;
using IntrinsicsCovariance = Eigen::Matrix<double, kNumIntrinsics, kNumIntrinsics>;

std::string Format(const char* format, double a, double b = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

CalibrationResult Refuse(CalibrationResult result, const std::string& why) {
  result.status = CalibrationStatus::kRefused;
  result.message = why;
  return result;
}

// The 1-sigma uncertainty (px, largest principal axis) of where the rays through the image
// corners land, from the intrinsics covariance: where too little coverage of the image leaves
// the distortion least known.
double CornerProjectionStd(const CameraModel& camera, const IntrinsicsCovariance& covariance) {
  const double u_max = camera.width - 0.5;
  const double v_max = camera.height - 0.5;
  const std::array<Eigen::Vector2d, 4> corners = {
      Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(u_max, -0.5), Eigen::Vector2d(-0.5, v_max),
      Eigen::Vector2d(u_max, v_max)};
  double worst = 0.0;
  for (const Eigen::Vector2d& uv : corners) {
    Eigen::Vector3d ray;
    try {
      ray = camera.Unproject(uv);
    } catch (const std::runtime_error&) {
      // The distortion does not invert out there; the pinhole ray is as good a probe.
      ray = Eigen::Vector3d((uv.x() - camera.cx()) / camera.fx(),
                            (uv.y() - camera.cy()) / camera.fy(), 1.0);
    }
    Eigen::Vector2d projected;
    Eigen::Matrix<double, 2, kNumIntrinsics> J_params;
    if (!camera.Project(ray, &projected, nullptr, &J_params)) continue;
    const Eigen::Matrix2d cov_uv = J_params * covariance * J_params.transpose();
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov_uv).eigenvalues()[1];
    worst = std::max(worst, std::sqrt(std::max(largest, 0.0)));
  }
  return worst;
}

// CalibrationConditioning::plane_orientation_spread_deg of the refined views.
double PlaneOrientationSpreadDeg(const CalibrationData& data, const CalibrationRefinement& refined,
                                 int min_points_per_view) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  int views = 0;
  for (std::size_t i : refined.used_images()) {
    const Eigen::Matrix3d R_cam_target = refined.T_cam_target(i).linear();
    for (const PatchView& patch : data.images[i].patches) {
      if (static_cast<int>(patch.size()) < min_points_per_view) continue;
      const Eigen::Vector3d n_cam = R_cam_target * patch.T_target_patch.linear().col(2);
      scatter += n_cam * n_cam.transpose();
      ++views;
    }
  }
  if (views == 0) return 0.0;
  const Eigen::Vector3d lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter / views).eigenvalues();  // ascending
  return 2.0 * std::asin(std::sqrt(std::clamp(lambda[1], 0.0, 1.0))) * 180.0 / M_PI;
}

}  // namespace

CalibrationResult CalibrateCamera(const CalibrationData& data, const CalibrationOptions& options) {
  options.Validate();
  data.Validate();

  CalibrationResult result;
  result.camera.width = data.width;
  result.camera.height = data.height;

  // 1. Zhang's closed form on every planar view; its conditioning is the first test.
  const std::vector<calib_internal::PlanarView> views =
      calib_internal::EstimatePlanarViews(data, options);
  std::vector<Eigen::Matrix3d> homographies;
  for (const calib_internal::PlanarView& view : views) homographies.push_back(view.H_image_plane);
  const ZhangIntrinsics zhang = EstimateZhangIntrinsics(homographies, data.width, data.height);
  CalibrationConditioning& conditioning = result.conditioning;
  conditioning.num_views = static_cast<int>(views.size());
  conditioning.zhang_singular_values = zhang.singular_values;
  conditioning.zhang_null_space_ratio = zhang.null_space_ratio;
  conditioning.zhang_relative_sigma4 = zhang.relative_sigma4;
  const std::string num_views = std::to_string(views.size()) + " planar view(s)";
  if (zhang.relative_sigma4 < options.min_zhang_relative_sigma4) {
    return Refuse(result, "degenerate views: the " + num_views +
                              " do not determine the intrinsics (Zhang's system: sigma4/sigma1 = " +
                              Format("%.3g < %.3g", zhang.relative_sigma4,
                                     options.min_zhang_relative_sigma4) +
                              "): fewer than two plane orientations were seen");
  }

  // 2. Refine from Zhang's camera and from the centred-principal-point camera, keep the better
  // fit: with weak views noise can put Zhang's principal point far off and the refinement in a
  // wrong valley, which the other start avoids.
  std::vector<Eigen::Matrix3d> starts;
  if (zhang.valid) starts.push_back(zhang.K);
  if (const auto K = calib_internal::CentredPrincipalPointCamera(views, data.width, data.height)) {
    starts.push_back(*K);
  }
  if (starts.empty()) {
    return Refuse(result, "degenerate views: no camera matrix fits the " + num_views + " (" +
                              zhang.message + ")");
  }
  std::unique_ptr<CalibrationRefinement> best;
  std::string failure;
  for (const Eigen::Matrix3d& K0 : starts) {
    auto refinement = std::make_unique<CalibrationRefinement>(
        data, options, K0, calib_internal::InitialTargetPoses(data, views, K0));
    if (!refinement->Solve()) {
      failure = refinement->message();
      continue;
    }
    CameraModel candidate = result.camera;
    candidate.params = refinement->params();
    try {
      candidate.Validate();
    } catch (const std::invalid_argument& e) {
      failure = e.what();
      continue;
    }
    if (!best || refinement->final_cost() < best->final_cost()) best = std::move(refinement);
  }
  if (!best) return Refuse(result, "refinement failed: " + failure);

  const CalibrationRefinement& refined = *best;
  result.camera.params = refined.params();
  result.iterations = refined.iterations();
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    if (std::find(refined.used_images().begin(), refined.used_images().end(), i) ==
        refined.used_images().end()) {
      result.skipped_images.push_back(i);
    }
  }
  const int dof = 2 * refined.num_points() - refined.num_free_intrinsics() -
                  6 * static_cast<int>(refined.used_images().size());
  if (dof <= 0) {
    return Refuse(result, "degenerate views: " + std::to_string(refined.num_points()) +
                              " points in " + std::to_string(refined.used_images().size()) +
                              " image(s) leave no redundancy for the intrinsics");
  }

  // Per-image and overall reprojection errors, without the robust loss.
  double sum_sq = 0.0;
  for (std::size_t i : refined.used_images()) {
    CalibratedImage out;
    out.index = i;
    out.t_ns = data.images[i].t_ns;
    out.T_cam_target = refined.T_cam_target(i);
    double image_sq = 0.0;
    for (const PatchView& patch : data.images[i].patches) {
      for (std::size_t k = 0; k < patch.size(); ++k) {
        Eigen::Vector2d uv;
        if (!result.camera.Project(out.T_cam_target * patch.points_target[k], &uv)) {
          return Refuse(result, "refinement put target points behind the camera");
        }
        image_sq += (uv - patch.pixels[k]).squaredNorm();
        ++out.num_points;
      }
    }
    out.rms_px = std::sqrt(image_sq / out.num_points);
    sum_sq += image_sq;
    result.images.push_back(out);
  }
  result.num_points = refined.num_points();
  result.rms_px = std::sqrt(sum_sq / refined.num_points());

  // The geometry of the views, before any noise-dependent test.
  conditioning.plane_orientation_spread_deg =
      PlaneOrientationSpreadDeg(data, refined, options.min_points_per_view);
  if (conditioning.plane_orientation_spread_deg < options.min_plane_orientation_spread_deg) {
    return Refuse(result, "degenerate views: the " + num_views + " are (nearly) parallel planes " +
                              Format("(orientations span %.2f deg < %.2f deg)",
                                     conditioning.plane_orientation_spread_deg,
                                     options.min_plane_orientation_spread_deg) +
                              ", which cannot determine the intrinsics");
  }

  // 3. Covariance of the intrinsics, and the second set of tests on it.
  IntrinsicsCovariance unit_covariance;
  if (!refined.IntrinsicsCovariance(&unit_covariance)) {
    return Refuse(result,
                  "degenerate views: the information matrix of the intrinsics is rank deficient "
                  "(some parameters are not determined by these images)");
  }
  result.sigma_px = options.covariance_scaling == CovarianceScaling::kKnownPixelSigma
                        ? options.pixel_sigma_px
                        : std::sqrt(sum_sq / dof);
  result.intrinsics_covariance = unit_covariance * (result.sigma_px * result.sigma_px);
  result.param_std = result.intrinsics_covariance.diagonal().cwiseMax(0.0).cwiseSqrt();

  const double fx = result.camera.fx(), fy = result.camera.fy();
  conditioning.relative_focal_std =
      std::max(result.param_std[kIndexFx] / fx, result.param_std[kIndexFy] / fy);
  conditioning.principal_point_std =
      std::max(result.param_std[kIndexCx], result.param_std[kIndexCy]) / (0.5 * (fx + fy));
  conditioning.corner_std_px = CornerProjectionStd(result.camera, result.intrinsics_covariance);
  if (conditioning.relative_focal_std > options.max_relative_focal_std) {
    return Refuse(result,
                  "degenerate views: the focal length is not determined (std " +
                      Format("%.2f%% of f > %.2f%%)", 100.0 * conditioning.relative_focal_std,
                             100.0 * options.max_relative_focal_std));
  }
  if (conditioning.principal_point_std > options.max_principal_point_std) {
    return Refuse(result, "degenerate views: the principal point is not determined (std " +
                              Format("%.3g f > %.3g f)", conditioning.principal_point_std,
                                     options.max_principal_point_std));
  }
  if (options.max_corner_std_px > 0.0 && conditioning.corner_std_px > options.max_corner_std_px) {
    return Refuse(
        result,
        "degenerate views: too little of the image is covered for this "
        "distortion model: rays through the image corners are uncertain by " +
            Format("%.2f px (> %.2f px)", conditioning.corner_std_px, options.max_corner_std_px));
  }

  result.status = CalibrationStatus::kCalibrated;
  result.message = "calibrated from " + std::to_string(refined.used_images().size()) + " images (" +
                   num_views + ", " + std::to_string(refined.num_points()) + " points), " +
                   Format("RMS %.3f px", result.rms_px);
  return result;
}

}  // namespace camnet
