#pragma once
// A small synthetic camera network for the smoother tests and benchmark: the paper target
// (config/target_paper.yaml) on a robot that drives laps of a rectangle past wall cameras,
// corner detections with Gaussian noise, odometry from the project's odometry model, and
// per-camera "calibrated" intrinsics drawn around the truth from a known covariance (what a
// per-camera calibration would hand over). Ground truth for everything stays in the scene.
//
// Visibility follows the simulator's rules in short: the panel faces the camera within 70°,
// all four corners land in the image (2 px margin), sqrt(projected tag area) >= 15 px.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "camnet/calib/calibration_options.h"
#include "camnet/calib/pose_estimator.h"
#include "camnet/camera/camera_model.h"
#include "camnet/core/image_observation.h"
#include "camnet/estimation/estimator.h"
#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/odometry/odometry_model.h"
#include "camnet/target/target_config.h"
#include "camnet/target/target_model.h"

namespace camnet::smoother_testing {

struct SceneCamera {
  int cam = 0;
  Pose3 T_world_cam = Pose3::Identity();
  CameraModel truth;
  CameraModel calibrated;  // truth + a draw from `calibration_covariance`
  IntrinsicsCovariance calibration_covariance = IntrinsicsCovariance::Zero();
};

struct SceneStep {
  std::int64_t t_ns = 0;
  Pose2 truth;      // T_world_robot after this step
  Pose2 increment;  // measured odometry
  Mat3 increment_covariance = Mat3::Zero();
  std::vector<ImageObservation> images;  // taken at t_ns, after the step
};

struct Scene {
  TargetModel target;
  std::vector<SceneCamera> cameras;
  Pose2 start;
  std::int64_t t0_ns = 0;
  std::vector<SceneStep> steps;
  double pixel_sigma_px = 0.3;
};

struct SceneOptions {
  double width_m = 6.0;   // rectangle the robot drives (x extent)
  double height_m = 4.0;  // (y extent)
  int laps = 2;
  double step_m = 0.1;
  int num_cameras = 4;  // spread around the rectangle, outside it, looking in
  double pixel_sigma_px = 0.3;
  double odometry_scale = 1.0;  // multiplies every odometry variance
  // Images a camera takes per pass through its view (the office scenario's max_per_pass);
  // <= 0 takes one at every step while the target is visible.
  int max_images_per_pass = 0;
  // 1 sigma of the calibration error per intrinsic (IntrinsicsVector order).
  IntrinsicsVector calibration_sigma =
      (IntrinsicsVector() << 4.0, 4.0, 3.0, 3.0, 0.01, 0.005, 0.0004, 0.0004, 0.0).finished();
  std::uint64_t seed = 1;
};

inline TargetModel PaperTarget() {
  return LoadTarget(std::filesystem::path(CAMNET_SOURCE_DIR) / "config" / "target_paper.yaml");
}

inline CameraModel SceneWebcam() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 790.0, 786.0, 324.0, 236.0, -0.08, 0.05, 0.0008, -0.0005, 0.0;
  return camera;
}

// A camera at `eye` looking at `at`, image rows level.
inline Pose3 LookAt(const Vec3& eye, const Vec3& at) {
  const Vec3 z = (at - eye).normalized();
  const Vec3 x = z.cross(Vec3::UnitZ()).normalized();
  const Vec3 y = z.cross(x);
  Pose3 T = Pose3::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

// The tags camera `camera` detects on the target at T_world_robot, with corner noise.
inline ImageObservation Detect(const TargetModel& target, const CameraModel& camera,
                               const Pose3& T_world_cam, const Pose2& T_world_robot,
                               double sigma_px, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  const double min_cos = std::cos(70.0 * std::numbers::pi / 180.0);
  const Pose3 T_cam_robot = T_world_cam.inverse() * Lift(T_world_robot);
  ImageObservation observation;
  for (const TargetTag& tag : target.tags()) {
    const Pose3 T_cam_panel = T_cam_robot * target.panels().at(tag.panel).T_robot_panel;
    const Vec3 center = T_cam_panel * Vec3(tag.center_panel.x(), tag.center_panel.y(), 0.0);
    const Vec3 normal = T_cam_panel.linear().col(2);
    if (center.z() <= 0.0 || -normal.dot(center.normalized()) < min_cos) continue;
    TagObservation seen;
    seen.tag_id = tag.id;
    bool inside = true;
    for (int c = 0; c < 4; ++c) {
      Vec2 uv;
      if (!camera.Project(T_cam_panel * tag.corners_panel[c], &uv) || !camera.InImage(uv, 2.0)) {
        inside = false;
      }
      seen.corners[c] = uv;
    }
    if (!inside) continue;
    // The simulator's decoding limit: sqrt of the projected tag area >= 15 px.
    const Vec2 d02 = seen.corners[2] - seen.corners[0];
    const Vec2 d13 = seen.corners[3] - seen.corners[1];
    const double area = 0.5 * std::abs(d02.x() * d13.y() - d02.y() * d13.x());
    if (std::sqrt(area) < 15.0) continue;
    for (Vec2& uv : seen.corners) uv += Vec2(noise(rng), noise(rng));
    observation.tags.push_back(seen);
  }
  return observation;
}

inline Scene MakeScene(const SceneOptions& o) {
  std::mt19937_64 rng(o.seed);
  Scene scene{PaperTarget(), {}, Pose2{0.0, 0.0, 0.0}, 0, {}, o.pixel_sigma_px};
  // Cameras outside the rectangle, 1.9 m up and 1.6 m back from the path, looking at the
  // target's centre height on the path: the target passes ~2.1 m from the lens.
  const double perimeter = 2.0 * (o.width_m + o.height_m);
  auto on_path = [&](double s) -> std::pair<Vec2, Vec2> {  // point, outward normal
    s = std::fmod(s, perimeter);
    if (s < o.width_m) return {Vec2(s, 0.0), Vec2(0.0, -1.0)};
    s -= o.width_m;
    if (s < o.height_m) return {Vec2(o.width_m, s), Vec2(1.0, 0.0)};
    s -= o.height_m;
    if (s < o.width_m) return {Vec2(o.width_m - s, o.height_m), Vec2(0.0, 1.0)};
    s -= o.width_m;
    return {Vec2(0.0, o.height_m - s), Vec2(-1.0, 0.0)};
  };
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int i = 0; i < o.num_cameras; ++i) {
    // Away from the corners, where the robot turns in place.
    const double s = perimeter * (i + 0.5) / o.num_cameras + 0.7;
    const auto [p, n] = on_path(s);
    SceneCamera camera;
    camera.cam = i;
    const Vec3 eye(p.x() + 1.6 * n.x(), p.y() + 1.6 * n.y(), 1.9);
    camera.T_world_cam = LookAt(eye, Vec3(p.x(), p.y(), 0.49));
    camera.truth = SceneWebcam();
    camera.calibrated = camera.truth;
    for (int k = 0; k < kNumIntrinsics; ++k) {
      camera.calibration_covariance(k, k) = o.calibration_sigma[k] * o.calibration_sigma[k];
      camera.calibrated.params[k] += o.calibration_sigma[k] * n01(rng);
    }
    scene.cameras.push_back(camera);
  }
  OdometryNoise noise;
  noise.k_d *= o.odometry_scale;
  noise.k_r *= o.odometry_scale;
  noise.k_drift *= o.odometry_scale;
  const OdometryModel odometry(noise);
  // Rotate-then-translate steps: straight legs of step_m, a 90° turn in place at each corner.
  std::vector<Pose2> increments;
  const double legs[4] = {o.width_m, o.height_m, o.width_m, o.height_m};
  for (int lap = 0; lap < o.laps; ++lap) {
    for (double leg : legs) {
      const int n = static_cast<int>(std::round(leg / o.step_m));
      for (int k = 0; k < n; ++k) increments.push_back(Pose2{leg / n, 0.0, 0.0});
      increments.push_back(Pose2{0.0, 0.0, std::numbers::pi / 2.0});
    }
  }
  Pose2 truth = scene.start;
  std::int64_t t_ns = scene.t0_ns;
  std::vector<int> taken_this_pass(scene.cameras.size(), 0);
  for (const Pose2& increment : increments) {
    SceneStep step;
    t_ns += 300'000'000;
    truth = Compose(truth, increment);
    step.t_ns = t_ns;
    step.truth = truth;
    step.increment = odometry.Sample(increment, rng);
    step.increment_covariance = odometry.IncrementCovariance(step.increment);
    for (const SceneCamera& camera : scene.cameras) {
      // Tags decode to about 3 m: farther, nothing is seen (and nothing need be projected).
      if ((camera.T_world_cam.translation().head<2>() - Vec2(truth.x, truth.y)).norm() > 4.0) {
        taken_this_pass[camera.cam] = 0;
        continue;
      }
      ImageObservation image =
          Detect(scene.target, camera.truth, camera.T_world_cam, truth, o.pixel_sigma_px, rng);
      int& taken = taken_this_pass[camera.cam];
      if (image.tags.size() < 3) {
        taken = 0;  // the pass is over
        continue;
      }
      if (o.max_images_per_pass > 0 && taken >= o.max_images_per_pass) continue;
      ++taken;
      image.cam = camera.cam;
      image.t_ns = t_ns;
      step.images.push_back(std::move(image));
    }
    scene.steps.push_back(std::move(step));
  }
  return scene;
}

// The 6-DOF measurement the pipeline would derive from an image: PnP with the calibrated
// intrinsics, their uncertainty propagated into Cω.
inline std::optional<RelativePoseMeasurement> MeasurementOf(const Scene& scene,
                                                            const ImageObservation& image) {
  const SceneCamera& camera = scene.cameras.at(image.cam);
  PoseEstimateOptions options;
  options.pixel_sigma_px = scene.pixel_sigma_px;
  options.intrinsics_covariance = camera.calibration_covariance;
  return EstimateTargetPose(camera.calibrated, scene.target, image, options);
}

// Feeds the whole scene to a back-end in time order, as the pipeline does. Returns the
// back-end's online robot pose after each step (the filter's answer; a smoother's final
// trajectory comes from a solve). kFreeWithPrior smoothers get their priors here. The cameras
// in `poses_only` give their measurements without the image (no corners).
inline std::vector<Pose2> FeedScene(const Scene& scene, Estimator& estimator,
                                    const std::set<int>& poses_only = {}) {
  if (auto* smoother = dynamic_cast<NetworkSmoother*>(&estimator)) {
    for (const SceneCamera& camera : scene.cameras) {
      smoother->SetIntrinsicsPrior(camera.cam, camera.calibration_covariance);
    }
  }
  std::vector<Pose2> online;
  for (const SceneStep& step : scene.steps) {
    estimator.Propagate(step.t_ns, step.increment, step.increment_covariance);
    for (const ImageObservation& image : step.images) {
      const auto z = MeasurementOf(scene, image);
      if (!z) continue;
      const Observation observation{*z, poses_only.count(image.cam) != 0 ? nullptr : &image};
      if (estimator.HasCamera(image.cam)) {
        estimator.Observe(observation);
      } else {
        estimator.AddCamera(observation, &scene.cameras.at(image.cam).calibrated);
      }
    }
    online.push_back(estimator.RobotPose());
  }
  return online;
}

// The largest distance between two smoothers' positions of a scene camera, in units of the
// reference's own position uncertainty (the square root of its 3x3 position covariance's
// trace): two solves of the same problem that end at one minimum give a small fraction.
inline double LargestCameraOffsetInSigmas(const Scene& scene, const NetworkSmoother& smoother,
                                          const NetworkSmoother& reference) {
  double largest = 0.0;
  for (const SceneCamera& camera : scene.cameras) {
    const double sigma =
        std::sqrt(reference.CameraCovariance(camera.cam).topLeftCorner<3, 3>().trace());
    const double offset = (smoother.CameraPose(camera.cam).translation() -
                           reference.CameraPose(camera.cam).translation())
                              .norm();
    largest = std::max(largest, offset / sigma);
  }
  return largest;
}

// RMSE of the position error against the scene's truth, step by step (no alignment: the
// world frame is fixed by the first pose).
inline double Ate(const Scene& scene, const std::vector<Pose2>& poses) {
  double sum = 0.0;
  for (std::size_t k = 0; k < scene.steps.size(); ++k) {
    const Pose2& truth = scene.steps[k].truth;
    sum += std::pow(poses[k].x - truth.x, 2) + std::pow(poses[k].y - truth.y, 2);
  }
  return std::sqrt(sum / static_cast<double>(scene.steps.size()));
}

// A smoother trajectory (start + one pose per step) as one pose per step.
inline std::vector<Pose2> PerStep(const std::vector<StampedPose2>& trajectory) {
  std::vector<Pose2> poses;
  for (std::size_t k = 1; k < trajectory.size(); ++k) poses.push_back(trajectory[k].pose);
  return poses;
}

}  // namespace camnet::smoother_testing
