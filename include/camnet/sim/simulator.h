#pragma once
// The simulated run, one step at a time: the robot drives (true poses follow
// the commanded steps exactly; the odometry reports them with the odometry
// model's noise), performs calibration manoeuvres, and the fixed cameras take
// images by a policy. Everything is recorded and comes out as a Dataset.
//
// Image policy. A camera records nothing before its calibration. During its
// manoeuvre it takes exactly the manoeuvre's images (its calibration set, also
// written as a CalibrationSegment). Once calibrated it takes an image
// whenever at least observe.min_tags tags are visible, every
// observe.every_n_steps odometry records of a pass and at most
// observe.max_per_pass per pass (a pass ends when the target leaves its view).
//
// Time. The run starts at kSimulationStartNs with a zero odometry record.
// Each step takes StepDurationNs; each image taken while standing still takes
// motion.image_interval_s and gets its own (zero) odometry record, so every
// image time has an odometry record with the same t_ns.
//
// Determinism. Odometry noise comes from one generator seeded from `seed`;
// each image's noise from ImageSeed(seed, cam, t_ns). The same inputs give the
// same dataset, bit for bit.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "camnet/io/dataset.h"
#include "camnet/odometry/odometry_model.h"
#include "camnet/sim/fast_observation_source.h"
#include "camnet/sim/faults.h"
#include "camnet/sim/manoeuvre.h"
#include "camnet/sim/observation_source.h"
#include "camnet/world/motion.h"

namespace camnet {

inline constexpr std::int64_t kSimulationStartNs = 1'000'000'000;

struct ObservationPolicy {
  int min_tags = 4;       // >= 1: tags that must be visible for an image
  int every_n_steps = 1;  // >= 1: while visible, an image every n odometry records
  int max_per_pass = 10;  // >= 1: images per pass

  void Validate() const;  // std::invalid_argument
};

struct SimulatorOptions {
  MotionOptions motion;
  ObservationPolicy observe;
  LocalPath calibration_path = LocalPath::kRotationOnly;
  ManoeuvreOptions calibration;
  OdometryNoise odometry_noise;
  FastObservationOptions observation;  // visibility limits and pixel noise
  FaultOptions faults;                 // none by default (camnet/sim/faults.h)

  void Validate() const;  // std::invalid_argument
};

struct SimulationSummary {
  int cameras = 0;
  int calibrated_cameras = 0;
  int images = 0;           // images taken (each is one ObservationRequest)
  int detections = 0;       // tags reported, summed over images
  double distance_m = 0.0;  // driven, manoeuvres included
  double duration_s = 0.0;
};

class Simulator {
 public:
  // `source` makes the observations (default: the fast path with
  // options.observation). Throws std::invalid_argument for invalid options,
  // duplicate camera ids or an invalid camera.
  Simulator(std::vector<WorldCamera> cameras, const TargetModel& target, SimulatorOptions options,
            const Pose2& start, std::uint64_t seed,
            std::shared_ptr<const Occluder> occluder = nullptr,
            std::shared_ptr<const ObservationSource> source = nullptr);

  // One commanded step (rotate, then translate).
  void Step(const Pose2& increment);
  // Steps through the waypoints (StepsThroughWaypoints with motion.step_length_m).
  void DriveThrough(const std::vector<Eigen::Vector2d>& waypoints);
  // Performs the calibration manoeuvre in front of `cam` from the current pose
  // and marks the camera calibrated; returns the images it took. Throws
  // std::out_of_range for an unknown camera, std::runtime_error if the camera
  // cannot see the target from here.
  int Calibrate(int cam);

  bool IsCalibrated(int cam) const;
  const Pose2& pose() const { return pose_; }
  std::int64_t time_ns() const { return t_ns_; }
  double distance_m() const { return distance_m_; }
  const std::vector<WorldCamera>& cameras() const { return cameras_; }
  const VisibilityModel& visibility() const { return fast_->visibility(); }
  const SimulatorOptions& options() const { return options_; }

  // Every image taken so far, in time order (what a renderer would draw).
  const std::vector<ObservationRequest>& images() const { return images_; }
  // The observations with at least one tag, in time order.
  const std::vector<ImageObservation>& observations() const { return observations_; }
  // The odometry records so far (the first, at the start, with a zero increment), in time order.
  const std::vector<OdometryRecord>& odometry() const { return odometry_; }
  // The camera moves of options.faults done so far, each with the time it happened and the
  // camera's new pose. The dataset's ground truth keeps every camera's pose before its move.
  struct AppliedMove {
    int cam = 0;
    std::int64_t t_ns = 0;
    Eigen::Isometry3d T_world_cam_after = Eigen::Isometry3d::Identity();
  };
  const std::vector<AppliedMove>& applied_moves() const { return applied_moves_; }
  int outlier_tags() const { return outlier_tags_; }  // tags changed by ApplyOutliers

  // The run so far as a dataset with detections and ground truth (no image
  // files: images stays empty). `target_config` is the target YAML to store.
  Dataset MakeDataset(const std::string& name, const std::filesystem::path& target_config) const;
  SimulationSummary Summary() const;

 private:
  struct CameraState {
    bool calibrated = false;
    bool in_pass = false;
    int pass_records = 0;
    int pass_images = 0;
  };
  void Record(const Pose2& measured);
  void ApplyCameraMoves();
  void ApplyPolicy();
  bool TakeImage(int cam);

  std::vector<WorldCamera> cameras_;
  std::vector<WorldCamera> initial_cameras_;  // the ground truth: poses before any move
  SimulatorOptions options_;
  TargetModel target_;
  std::shared_ptr<const Occluder> occluder_;
  bool custom_source_ = false;
  std::vector<AppliedMove> applied_moves_;
  int outlier_tags_ = 0;
  std::uint64_t seed_;
  std::shared_ptr<const FastObservationSource> fast_;
  std::shared_ptr<const ObservationSource> source_;
  OdometryModel odometry_model_;
  std::mt19937_64 odometry_rng_;

  Pose2 start_;
  Pose2 pose_;
  std::int64_t t_ns_ = kSimulationStartNs;
  double distance_m_ = 0.0;
  int calibrating_ = -1;  // camera whose manoeuvre is running, -1 if none
  std::map<int, CameraState> state_;

  std::vector<OdometryRecord> odometry_;
  std::vector<StampedPose2> truth_;
  std::vector<ObservationRequest> images_;
  std::vector<ImageObservation> observations_;
  std::vector<CalibrationSegment> calibration_;
};

}  // namespace camnet
