#include "camnet/world/motion.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "camnet/core/limits.h"
#include "camnet/odometry/odometry_model.h"

namespace camnet {
namespace {

void CheckPositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("MotionOptions: ") + name + " must be > 0, got " +
                                std::to_string(value));
  }
}

constexpr double kMinLegLength = 1e-3;  // m

}  // namespace

void MotionOptions::Validate() const {
  CheckPositive(step_length_m, "step_length_m");
  CheckPositive(speed_mps, "speed_mps");
  CheckPositive(turn_rate_rad_s, "turn_rate_rad_s");
  CheckPositive(image_interval_s, "image_interval_s");
  // Shorter steps or intervals multiply the records without bound (docs/reliability.md).
  limits::CheckRange("MotionOptions: step_length_m", step_length_m, limits::kMinStepLengthM, 1e3,
                     "m");
  limits::CheckRange("MotionOptions: image_interval_s", image_interval_s,
                     limits::kMinImageIntervalS, 1e6, "s");
}

std::vector<Pose2> StepsThroughWaypoints(const Pose2& start,
                                         const std::vector<Eigen::Vector2d>& waypoints,
                                         double step_length_m) {
  CheckPositive(step_length_m, "step_length_m");
  std::vector<Pose2> steps;
  // Track the nominal pose exactly as a consumer composing the steps would, so
  // rounding never accumulates into a visible offset at the waypoints.
  Pose2 pose = start;
  for (const Eigen::Vector2d& goal : waypoints) {
    const Eigen::Vector2d delta = goal - Eigen::Vector2d(pose.x, pose.y);
    const double length = delta.norm();
    if (length < kMinLegLength) continue;
    const double turn = WrapAngle(std::atan2(delta.y(), delta.x()) - pose.theta);
    const double steps_in_leg = std::ceil(length / step_length_m - 1e-9);
    if (!(steps_in_leg + static_cast<double>(steps.size()) <=
          static_cast<double>(limits::kMaxSimulationSteps))) {
      throw std::invalid_argument("StepsThroughWaypoints: the route needs more than " +
                                  std::to_string(limits::kMaxSimulationSteps) + " steps of " +
                                  std::to_string(step_length_m) + " m (a waypoint " +
                                  std::to_string(length) +
                                  " m away): shorten the route or lengthen the step");
    }
    const int n = static_cast<int>(steps_in_leg);
    for (int i = 0; i < n; ++i) {
      // Re-aim every step at the goal: the remaining distance is split evenly.
      const Eigen::Vector2d rest = goal - Eigen::Vector2d(pose.x, pose.y);
      const double heading_turn =
          i == 0 ? turn : WrapAngle(std::atan2(rest.y(), rest.x()) - pose.theta);
      const Pose2 step = IncrementFromTurnAndDistance(heading_turn, rest.norm() / (n - i));
      steps.push_back(step);
      pose = Compose(pose, step);
    }
  }
  return steps;
}

Pose2 ApplySteps(const Pose2& start, const std::vector<Pose2>& steps) {
  Pose2 pose = start;
  for (const Pose2& s : steps) pose = Compose(pose, s);
  return pose;
}

double StepDistance(const Pose2& increment) {
  double dtheta = 0.0;
  double d = 0.0;
  TurnAndDistanceFromIncrement(increment, &dtheta, &d);
  return std::abs(d);
}

std::int64_t StepDurationNs(const Pose2& increment, const MotionOptions& options) {
  double dtheta = 0.0;
  double d = 0.0;
  TurnAndDistanceFromIncrement(increment, &dtheta, &d);
  const double seconds =
      std::abs(dtheta) / options.turn_rate_rad_s + std::abs(d) / options.speed_mps;
  const auto ns = static_cast<std::int64_t>(std::llround(seconds * 1e9));
  return ns < 1 ? 1 : ns;
}

}  // namespace camnet
