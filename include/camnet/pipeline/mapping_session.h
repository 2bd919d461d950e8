#pragma once
// The online mapping session: the paper's pipeline fed one event at a time, as a robot (or a
// closed-loop simulator) produces them. Events come in time order: an odometry record, a
// camera image (the session runs the detector), or the detections of one image. The session
//   - keeps each camera's state (camnet/pipeline/camera_status.h): collecting calibration
//     images, then calibrated from its first N usable ones (retried with more after a
//     refusal), then mapped; with delayed placement the robot pose of its first sighting is
//     held (the EKF clones it) and the camera is placed from it when the calibration is done;
//   - turns each later detection into z = T_cam_robot with C_w and feeds the EKF, with an
//     odometry-only estimate alongside;
//   - optionally keeps a live smoother fed the same measurements and re-solves it, warm-started
//     from its last answer, when a camera is added, every `resolve_every_s` seconds of run
//     time, and on request (RequestSolve);
//   - answers at any moment: the robot pose and covariance, each camera's pose, covariance and
//     status, and the seam's joint covariances (through the Estimator of either back-end).
// Finish() ends the run with the results `camnet map` writes: the EKF's run, and (when asked)
// the offline refinement of everything recorded (camnet/pipeline/smoothing.h: every image of a
// calibrated camera, its calibration images included, solved from three starts).
//
// `camnet map` and `compare` replay a dataset's events through a session (RunMapping in
// camnet/pipeline/run_mapping.h); `camnet online` feeds it from standard input; the explorer
// drives it in a closed loop. The batch preparation (MappingPipeline::Prepare) is the same
// camera tracker fed a whole dataset, so all of them calibrate and measure alike.
//
// Ties: events of equal time are taken in arrival order; an odometry record and detections of
// the same time go odometry first (the detections belong to the pose after it).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "camnet/core/gray_image.h"
#include "camnet/core/image_observation.h"
#include "camnet/core/odometry_record.h"
#include "camnet/estimation/ekf/ekf_linearity_probe.h"
#include "camnet/estimation/ekf/ekf_truth.h"
#include "camnet/estimation/estimator.h"
#include "camnet/io/dataset.h"
#include "camnet/io/png.h"
#include "camnet/odometry/odometry_model.h"
#include "camnet/pipeline/camera_status.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/smoothing.h"
#include "camnet/target/target_model.h"

namespace camnet {

// What the session must know about the run before its first event.
struct SessionSetup {
  std::string name = "online";                // the run's name in the results (Dataset::name)
  std::string dataset_id;                     // the data's identity in the results (Dataset::id)
  std::shared_ptr<const TargetModel> target;  // the target the robot carries (required)
  Pose2 initial_pose;  // at the first odometry record's time: fixes the world frame
  OdometryNoise odometry_noise;
  double pixel_sigma = 0.3;  // corner noise (px), for the smoother's weights
  // A camera's image size, asked for when it is first calibrated. Throws what it throws.
  std::function<ImageSize(int cam)> image_size;
};

// The setup a dataset describes (its dataset.yaml, target and image sizes: CameraImageSize).
SessionSetup SessionSetupOf(const Dataset& dataset, const std::filesystem::path& dataset_dir);

struct SessionOptions {
  MappingConfig config;  // pipeline, EKF and smoother settings (`camnet map --config`)
  // Keep a live smoother (fed what the EKF is fed; no delayed placement) and re-solve it.
  // It never measures a camera's calibration images (they come before the calibration), so
  // free intrinsics (`smoother: intrinsics: free`, the offline default, which counts on those
  // images) get the calibration's covariance as their prior in it instead: without either, a
  // camera passed once has intrinsics its few views cannot determine (kFreeWithPrior).
  bool live_smoother = false;
  bool resolve_on_new_camera = true;
  double resolve_every_s = 0.0;  // run time between re-solves (s, >= 0; 0: never)
  // Replaces a camera's calibrated intrinsics with these, uncertainty zero (studies that take
  // the calibration's error out; the calibration still runs, for its timing).
  std::map<int, CameraModel> known_intrinsics;
  // Finish also gives the EKF's joint covariance of every mapped camera (SessionResults::
  // ekf_camera_joint_covariance), for consistency checks of the whole map.
  bool ekf_joint_camera_covariance = false;
  // The true state for the ideal EKF (config.ekf.truth_jacobians: every Jacobian at the
  // truth; diagnosis in simulation only, docs/accuracy.md). Required with truth_jacobians and
  // ignored without; EkfTruthFromGroundTruth (camnet/pipeline/ekf_ground_truth.h) makes one
  // from a simulated dataset's ground truth, and RunMapping does when it is not given.
  std::shared_ptr<const EkfTruth> ekf_truth;
  // Diagnosis only: run the EKF with its linearity probe (Ekf::EnableLinearityProbe; needs
  // ekf_truth), whose report Finish returns (SessionResults::ekf_linearity).
  bool ekf_linearity_probe = false;
  void Validate() const;  // std::invalid_argument naming the field
};

// Finish()'s answer.
struct SessionResults {
  Dataset run;           // the run as recorded: setup, odometry, detections (no images)
  PreparedRun prepared;  // calibrations and measurements, as the batch preparation gives them
  MappingRun ekf;        // the EKF's run and the dead reckoning
  std::optional<SmoothingRun> smoother;  // the offline refinement, when asked for
  // With SessionOptions::ekf_joint_camera_covariance: 6n x 6n in the order of
  // ekf.results.estimate.cameras (Estimator::CamerasCovariance); else empty.
  Eigen::MatrixXd ekf_camera_joint_covariance;
  // With SessionOptions::ekf_linearity_probe: the probe's report at the end of the run.
  std::optional<EkfLinearityReport> ekf_linearity;
};

class MappingSession {
 public:
  // Throws std::invalid_argument for invalid options.
  MappingSession(SessionSetup setup, SessionOptions options);
  ~MappingSession();
  MappingSession(const MappingSession&) = delete;
  MappingSession& operator=(const MappingSession&) = delete;

  // --- events (each throws std::invalid_argument when its time is before the latest event's)
  // The first record starts the estimators at setup.initial_pose (its increment is ignored: a
  // run's first record only marks the time of the initial pose).
  void AddOdometry(const OdometryRecord& record);
  // Runs the detector (config.pipeline.detector) on the image, then AddDetections.
  void AddImage(int cam, std::int64_t t_ns, const GrayImage& image);
  void AddDetections(const ImageObservation& observation);
  // Re-solves the live smoother now (no-op without one).
  void RequestSolve();
  // From now on, detections of these cameras are dropped (time-checked, then neither recorded
  // nor measured), until the next call; an empty set mutes none. The explorer mutes the
  // cameras a robot passes when it is to be seen only where it stops
  // (ExplorationOptions::sightings).
  void MuteCameras(std::set<int> cams);
  int MutedDetections() const;  // dropped so far

  // --- the state at any moment
  bool Started() const;  // an odometry record arrived
  std::int64_t TimeNs() const;
  // The EKF (throws std::logic_error before the first odometry record).
  const Estimator& Filter() const;
  // The live smoother after its latest re-solve; nullptr without one.
  const Estimator* LiveSmoother() const;
  // The back-end the caller names (kSmoother needs live_smoother).
  const Estimator& Belief(bool smoother) const;
  CameraStatus Camera(int cam) const;
  std::vector<CameraStatus> Cameras() const;  // every camera seen, ascending id
  // A calibrated camera's calibration (its intrinsics and their covariance, as the session
  // measures with them); nullptr before it is calibrated.
  const CalibrationResult* Calibration(int cam) const;
  const FilterStatistics& FilterStats() const;
  int NumResolves() const;                     // live smoother solves so far
  const SmootherSummary* LastResolve() const;  // nullptr before the first

  // --- the end: the EKF's results and, with `smooth`, the offline refinement of the whole
  // recorded run (started from the EKF's map too, SmoothingOptions::alternative_starts). Throws
  // std::invalid_argument before the first odometry record. The session stays usable.
  SessionResults Finish(bool smooth, const PipelineProgress& progress = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace camnet
