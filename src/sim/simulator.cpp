#include "camnet/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace camnet {

void ObservationPolicy::Validate() const {
  if (min_tags < 1) throw std::invalid_argument("ObservationPolicy: min_tags must be >= 1");
  if (every_n_steps < 1) {
    throw std::invalid_argument("ObservationPolicy: every_n_steps must be >= 1");
  }
  if (max_per_pass < 1) throw std::invalid_argument("ObservationPolicy: max_per_pass must be >= 1");
}

void SimulatorOptions::Validate() const {
  motion.Validate();
  observe.Validate();
  calibration.Validate();
  odometry_noise.Validate();
  observation.Validate();
  faults.Validate();
}

Simulator::Simulator(std::vector<WorldCamera> cameras, const TargetModel& target,
                     SimulatorOptions options, const Pose2& start, std::uint64_t seed,
                     std::shared_ptr<const Occluder> occluder,
                     std::shared_ptr<const ObservationSource> source)
    : cameras_(std::move(cameras)),
      initial_cameras_(cameras_),
      options_(options),
      target_(target),
      occluder_(occluder),
      custom_source_(source != nullptr),
      seed_(seed),
      fast_(std::make_shared<FastObservationSource>(cameras_, target, options.observation,
                                                    std::move(occluder))),
      source_(source ? std::move(source) : fast_),
      odometry_model_(options.odometry_noise),
      // A stream of its own, so adding images never changes the odometry noise.
      odometry_rng_(seed ^ 0x6f646f6d65747279ull),
      start_(start),
      pose_(start) {
  options_.Validate();
  for (const WorldCamera& c : cameras_) state_[c.id] = CameraState{};
  for (const CameraMove& m : options_.faults.camera_moves) {
    if (state_.count(m.cam) == 0) {
      throw std::invalid_argument("Simulator: faults.camera_moves names camera " +
                                  std::to_string(m.cam) + ", which is not in the world");
    }
    if (custom_source_) {
      throw std::invalid_argument(
          "Simulator: faults.camera_moves need the fast observation path (a moved camera is "
          "not re-rendered)");
    }
  }
  pose_.theta = WrapAngle(pose_.theta);
  start_ = pose_;
  odometry_.push_back({t_ns_, Pose2{}});
  truth_.push_back({t_ns_, pose_});
}

bool Simulator::IsCalibrated(int cam) const {
  const auto it = state_.find(cam);
  if (it == state_.end()) throw std::out_of_range("no camera with id " + std::to_string(cam));
  return it->second.calibrated;
}

void Simulator::Record(const Pose2& measured) {
  // A clock jump shifts the odometry's stamps only; truth and images keep the true clock.
  std::int64_t stamp = t_ns_;
  for (const ClockJump& j : options_.faults.clock_jumps) {
    if (t_ns_ - kSimulationStartNs >= static_cast<std::int64_t>(std::llround(j.t_s * 1e9))) {
      stamp += static_cast<std::int64_t>(std::llround(j.jump_s * 1e9));
    }
  }
  odometry_.push_back({stamp, measured});
  truth_.push_back({t_ns_, pose_});
  ApplyCameraMoves();
  ApplyPolicy();
}

void Simulator::ApplyCameraMoves() {
  bool moved = false;
  for (const CameraMove& m : options_.faults.camera_moves) {
    const std::int64_t at = kSimulationStartNs + std::llround(m.t_s * 1e9);
    if (t_ns_ < at) continue;
    const bool done = std::any_of(applied_moves_.begin(), applied_moves_.end(),
                                  [&](const AppliedMove& a) { return a.cam == m.cam; });
    if (done) continue;
    for (WorldCamera& c : cameras_) {
      if (c.id != m.cam) continue;
      const Eigen::Vector3d rotation = m.rotation_deg * (std::numbers::pi / 180.0);
      Eigen::Isometry3d T = c.T_world_cam;
      T.translation() += m.translation_m;
      if (rotation.norm() > 0.0) {
        T.linear() = T.linear() *
                     Eigen::AngleAxisd(rotation.norm(), rotation.normalized()).toRotationMatrix();
      }
      c.T_world_cam = T;
      applied_moves_.push_back({m.cam, t_ns_, T});
      moved = true;
    }
  }
  if (!moved) return;
  fast_ =
      std::make_shared<FastObservationSource>(cameras_, target_, options_.observation, occluder_);
  source_ = fast_;
}

void Simulator::Step(const Pose2& increment) {
  const Pose2 measured = odometry_model_.Sample(increment, odometry_rng_);
  t_ns_ += StepDurationNs(increment, options_.motion);
  pose_ = Compose(pose_, increment);
  distance_m_ += StepDistance(increment);
  Record(measured);
}

void Simulator::DriveThrough(const std::vector<Eigen::Vector2d>& waypoints) {
  for (const Pose2& step : StepsThroughWaypoints(pose_, waypoints, options_.motion.step_length_m)) {
    Step(step);
  }
}

void Simulator::ApplyPolicy() {
  const ObservationPolicy& policy = options_.observe;
  for (const WorldCamera& camera : cameras_) {
    CameraState& s = state_[camera.id];
    if (!s.calibrated || camera.id == calibrating_) continue;
    const bool visible =
        static_cast<int>(visibility().Visible(camera, Lift(pose_)).size()) >= policy.min_tags;
    if (!visible) {
      s.in_pass = false;
      continue;
    }
    if (!s.in_pass) {
      s.in_pass = true;
      s.pass_records = 0;
      s.pass_images = 0;
    }
    if (s.pass_records % policy.every_n_steps == 0 && s.pass_images < policy.max_per_pass) {
      TakeImage(camera.id);
      ++s.pass_images;
    }
    ++s.pass_records;
  }
}

bool Simulator::TakeImage(int cam) {
  // A gap takes out the images of a calibrated camera, never a calibration image.
  if (cam != calibrating_ && ImageMissing(options_.faults, cam, t_ns_, kSimulationStartNs)) {
    return false;
  }
  ObservationRequest request;
  request.cam = cam;
  request.t_ns = t_ns_;
  request.T_world_robot = pose_;
  request.seed = ImageSeed(seed_, cam, t_ns_);
  images_.push_back(request);
  ImageObservation obs = source_->Observe(request);
  if (cam != calibrating_)
    outlier_tags_ += ApplyOutliers(options_.faults, target_, FindCamera(cameras_, cam).camera,
                                   request.seed, &obs);
  const bool any = !obs.tags.empty();
  if (any) observations_.push_back(std::move(obs));
  return any;
}

int Simulator::Calibrate(int cam) {
  const WorldCamera& camera = FindCamera(cameras_, cam);
  const Manoeuvre m =
      PlanManoeuvre(options_.calibration_path, pose_, camera, visibility(), options_.calibration);
  CalibrationSegment segment;
  segment.cam = cam;
  segment.manoeuvre = LocalPathName(m.path);
  segment.t_begin_ns = t_ns_;
  calibrating_ = cam;
  const std::int64_t interval_ns =
      static_cast<std::int64_t>(std::llround(options_.motion.image_interval_s * 1e9));
  int taken = 0;
  for (const ManoeuvreStep& step : m.steps) {
    Step(step.increment);
    for (int i = 0; i < step.images; ++i) {
      // The robot stands still: time passes, the odometry reports no motion.
      t_ns_ += interval_ns;
      Record(odometry_model_.Sample(Pose2{}, odometry_rng_));
      // An image of nothing (a stop where no tag shows) is not taken.
      if (!visibility().Visible(camera, Lift(pose_)).empty()) {
        TakeImage(cam);
        ++taken;
      }
    }
  }
  calibrating_ = -1;
  segment.t_end_ns = t_ns_;
  calibration_.push_back(segment);
  CameraState& s = state_[cam];
  s.calibrated = true;
  s.in_pass = false;
  return taken;
}

Dataset Simulator::MakeDataset(const std::string& name,
                               const std::filesystem::path& target_config) const {
  Dataset d;
  d.name = name;
  d.target_config = target_config;
  d.initial_pose = start_;
  d.odometry_noise = options_.odometry_noise;
  d.pixel_sigma = options_.observation.pixel_sigma;
  for (const WorldCamera& c : cameras_) d.cameras.push_back(c.id);
  std::sort(d.cameras.begin(), d.cameras.end());
  d.odometry = odometry_;
  d.detections = observations_;
  GroundTruth gt;
  gt.robot = truth_;
  for (int id : d.cameras) {
    const WorldCamera& camera = FindCamera(initial_cameras_, id);
    gt.cameras.push_back(CameraTruth{camera.id, camera.T_world_cam, camera.camera});
  }
  d.groundtruth = std::move(gt);
  d.calibration = calibration_;
  return d;
}

SimulationSummary Simulator::Summary() const {
  SimulationSummary s;
  s.cameras = static_cast<int>(cameras_.size());
  for (const auto& [id, state] : state_) s.calibrated_cameras += state.calibrated ? 1 : 0;
  s.images = static_cast<int>(images_.size());
  for (const ImageObservation& o : observations_) s.detections += static_cast<int>(o.tags.size());
  s.distance_m = distance_m_;
  s.duration_s = static_cast<double>(t_ns_ - kSimulationStartNs) * 1e-9;
  return s;
}

}  // namespace camnet
