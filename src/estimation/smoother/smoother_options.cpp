#include "camnet/estimation/smoother/smoother_options.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "camnet/core/limits.h"
namespace camnet {
namespace {

// NaN fails every comparison, so `!(value > 0)` rejects it with the field's message.
void RequirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("SmootherOptions.") + field +
                                " must be finite and > 0 (got " + std::to_string(value) + ")");
  }
}

}  // namespace

void SmootherOptions::Validate() const {
  RequirePositive(keyframe_distance_m, "keyframe_distance_m");
  RequirePositive(keyframe_angle_rad, "keyframe_angle_rad");
  RequirePositive(pixel_sigma_px, "pixel_sigma_px");
  RequirePositive(corner_loss_scale_px, "corner_loss_scale_px");
  RequirePositive(pose_loss_scale, "pose_loss_scale");
  RequirePositive(odometry_min_sigma_m, "odometry_min_sigma_m");
  RequirePositive(odometry_min_sigma_rad, "odometry_min_sigma_rad");
  RequirePositive(function_tolerance, "function_tolerance");
  RequirePositive(parameter_tolerance, "parameter_tolerance");
  limits::CheckRange("SmootherOptions.max_iterations", max_iterations, 1, limits::kMaxIterations);
  limits::CheckThreadCount("SmootherOptions.num_threads", num_threads);
  if (intrinsics != SmootherIntrinsics::kFixed) {
    bool any = false;
    for (bool f : free_intrinsics) any = any || f;
    if (!any) {
      throw std::invalid_argument(
          "SmootherOptions.free_intrinsics selects no parameter, but intrinsics is not kFixed");
    }
  }
}

}  // namespace camnet
