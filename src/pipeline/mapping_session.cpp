#include "camnet/pipeline/mapping_session.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "camnet/detection/gray_image_view.h"
#include "camnet/detection/tag_detector.h"
#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/target/target_config.h"
#include "pipeline/camera_tracker.h"
#include "pipeline/estimator_feed.h"

namespace camnet {

using pipeline_internal::CameraTracker;
using pipeline_internal::EstimatorFeed;

SessionSetup SessionSetupOf(const Dataset& dataset, const std::filesystem::path& dataset_dir) {
  SessionSetup setup;
  setup.name = dataset.name;
  setup.dataset_id = dataset.id;
  setup.target = std::make_shared<const TargetModel>(LoadTarget(dataset.target_config));
  setup.initial_pose = dataset.initial_pose;
  setup.odometry_noise = dataset.odometry_noise;
  setup.pixel_sigma = dataset.pixel_sigma;
  // The lookup keeps what it needs of the dataset, not the dataset itself.
  Dataset sizes;
  sizes.images = dataset.images;
  sizes.groundtruth = dataset.groundtruth;
  setup.image_size = [sizes = std::move(sizes), dataset_dir](int cam) {
    return CameraImageSize(sizes, dataset_dir, cam);
  };
  return setup;
}

void SessionOptions::Validate() const {
  config.pipeline.Validate();
  config.ekf.Validate();
  config.smoothing.Validate();
  if (!(resolve_every_s >= 0.0) || !std::isfinite(resolve_every_s)) {
    throw std::invalid_argument("SessionOptions: resolve_every_s must be finite and >= 0, got " +
                                std::to_string(resolve_every_s));
  }
  for (const auto& [cam, model] : known_intrinsics) model.Validate();
  if (config.ekf.truth_jacobians && !ekf_truth) {
    throw std::invalid_argument(
        "SessionOptions: config.ekf.truth_jacobians (the ideal EKF) needs the true state, and "
        "ekf_truth is not set");
  }
  if (ekf_linearity_probe && !ekf_truth) {
    throw std::invalid_argument(
        "SessionOptions: ekf_linearity_probe needs the true state, and ekf_truth is not set");
  }
}

namespace {

// The smoother's input without what the EKF found to come from moved cameras: each moved
// camera's detections from the move's onset on are left out, so the offline pass maps the
// camera where it was before the move instead of averaging the two poses (the EKF maps the
// new pose as the new identity; docs/reliability.md).
PreparedRun WithoutMovedDetections(PreparedRun prepared,
                                   const std::vector<CameraMoveReport>& moves) {
  if (moves.empty()) return prepared;
  const auto after_move = [&](int cam, std::int64_t t_ns) {
    for (const CameraMoveReport& m : moves) {
      if (m.cam == cam && t_ns >= m.t_onset_ns) return true;
    }
    return false;
  };
  for (ImageObservation& detection : prepared.detections) {
    if (after_move(detection.cam, detection.t_ns)) detection.tags.clear();
  }
  std::vector<RelativePoseMeasurement> measurements;
  std::vector<std::size_t> measurement_detection;
  std::vector<Mat6> shared;
  for (std::size_t i = 0; i < prepared.measurements.size(); ++i) {
    if (after_move(prepared.measurements[i].cam, prepared.measurements[i].t_ns)) continue;
    measurements.push_back(prepared.measurements[i]);
    measurement_detection.push_back(prepared.measurement_detection[i]);
    shared.push_back(prepared.measurement_shared_covariance[i]);
  }
  prepared.measurements = std::move(measurements);
  prepared.measurement_detection = std::move(measurement_detection);
  prepared.measurement_shared_covariance = std::move(shared);
  return prepared;
}

const TargetModel& Target(const SessionSetup& setup) {
  if (!setup.target) throw std::invalid_argument("MappingSession: the setup has no target");
  return *setup.target;
}

}  // namespace

struct MappingSession::Impl {
  Impl(SessionSetup s, SessionOptions o)
      : setup(std::move(s)),
        options((o.Validate(), std::move(o))),
        pipeline(options.config.pipeline),
        odometry_model(setup.odometry_noise),
        tracker(
            Target(setup), options.config.pipeline,
            [this](int cam) {
              // A camera's own images tell its size; else the setup does.
              const auto it = image_sizes.find(cam);
              return it != image_sizes.end() ? it->second : setup.image_size(cam);
            },
            options.known_intrinsics) {
    if (!setup.image_size) {
      throw std::invalid_argument("MappingSession: the setup has no image size lookup");
    }
  }

  // A corner outside its camera's image is no detection of that camera (datasets refuse the
  // same: ReadDetectionsCsv with sizes). A camera whose size nothing tells yet is not checked
  // (the tracker asks for it when it needs it, and fails then).
  void CheckInsideImage(const ImageObservation& observation) {
    if (observation.tags.empty()) return;
    const int cam = observation.cam;
    auto known = image_sizes.find(cam);
    if (known == image_sizes.end()) known = setup_sizes.find(cam);
    if (known == setup_sizes.end()) {
      try {
        known = setup_sizes.emplace(cam, setup.image_size(cam)).first;
      } catch (const std::runtime_error&) {
        return;
      }
    }
    const ImageSize size = known->second;
    for (const TagObservation& tag : observation.tags) {
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d& c = tag.corners[k];
        if (c.x() >= -0.5 && c.x() <= size.width - 0.5 && c.y() >= -0.5 &&
            c.y() <= size.height - 0.5) {
          continue;
        }
        std::ostringstream msg;
        msg << "detections of camera " << cam << " at " << observation.t_ns << " ns: corner " << k
            << " of tag " << tag.tag_id << " at (" << c.x() << ", " << c.y()
            << ") px lies outside the " << size.width << "x" << size.height << " image of camera "
            << cam << " (u in [-0.5, " << size.width - 0.5 << "], v in [-0.5, " << size.height - 0.5
            << "])";
        throw std::invalid_argument(msg.str());
      }
    }
  }

  void CheckTime(std::int64_t t_ns, const char* what) {
    if (any_event && t_ns < t_latest_ns) {
      throw std::invalid_argument(std::string(what) + " at " + std::to_string(t_ns) +
                                  " ns: time goes backwards (latest event at " +
                                  std::to_string(t_latest_ns) + " ns)");
    }
    any_event = true;
    t_latest_ns = t_ns;
  }

  void Start(std::int64_t t0_ns) {
    ekf = std::make_unique<Ekf>(setup.initial_pose, Mat3::Zero(), t0_ns, options.config.ekf);
    if (options.config.ekf.truth_jacobians || options.ekf_linearity_probe) {
      ekf->SetTruth(options.ekf_truth);
    }
    if (options.ekf_linearity_probe) ekf->EnableLinearityProbe();
    feed = std::make_unique<EstimatorFeed>(*ekf, "ekf", setup.initial_pose, t0_ns, odometry_model,
                                           options.config.pipeline, /*dead_reckoning=*/true);
    if (options.live_smoother) {
      SmootherOptions smoother_options = options.config.smoothing.smoother;
      if (setup.pixel_sigma > 0.0) smoother_options.pixel_sigma_px = setup.pixel_sigma;
      // The calibration images stay out of the live smoother: their calibration's prior
      // stands in for them (SessionOptions::live_smoother).
      if (smoother_options.intrinsics == SmootherIntrinsics::kFree) {
        smoother_options.intrinsics = SmootherIntrinsics::kFreeWithPrior;
      }
      smoother = std::make_unique<NetworkSmoother>(setup.initial_pose, Mat3::Zero(), t0_ns,
                                                   setup.target.get(), smoother_options);
      smoother_feed =
          std::make_unique<EstimatorFeed>(*smoother, "smoother", setup.initial_pose, t0_ns,
                                          odometry_model, options.config.pipeline, false);
    }
    t_last_resolve_ns = t0_ns;
  }

  void Resolve() {
    if (!smoother || smoother->Cameras().empty()) return;
    try {
      last_resolve = smoother->Solve();
    } catch (const std::exception& e) {  // Ceres rejected the problem: keep the last answer
      last_resolve = SmootherSummary{};
      last_resolve->message = e.what();
    }
    ++num_resolves;
    t_last_resolve_ns = t_latest_ns;
  }

  void Measure(const CameraTracker::Step& step) {
    const ImageObservation& image = tracker.Log().detections[step.detection];
    const int cam = image.cam;
    const Observation observation{step.measurement->z, &image, step.measurement->shared_covariance};
    const CameraModel* intrinsics = &tracker.Outcome(cam).result.camera;
    if (!feed) {
      ++dropped_before_start;
      return;
    }
    std::optional<Observation> placement;
    if (const auto it = placements.find(cam); it != placements.end()) {
      placement = Observation{it->second.z, &tracker.Log().detections[placement_detection.at(cam)],
                              it->second.shared_covariance};
    }
    feed->Measure(observation, intrinsics, placement ? &*placement : nullptr);
    if (smoother_feed) {
      const bool was_mapped = smoother->HasCamera(cam);
      // Before the camera is mapped (its prior must come first); the calibration is final.
      if (!was_mapped) {
        smoother->SetIntrinsicsPrior(cam, tracker.Outcome(cam).result.intrinsics_covariance);
      }
      smoother_feed->Measure(observation, intrinsics, nullptr);
      if (!was_mapped && smoother->HasCamera(cam) && options.resolve_on_new_camera) Resolve();
    }
  }

  SessionSetup setup;
  SessionOptions options;
  MappingPipeline pipeline;
  OdometryModel odometry_model;
  CameraTracker tracker;
  std::unique_ptr<TagDetector> detector;  // built at the first image
  std::map<int, ImageSize> image_sizes;   // of each camera's first image
  std::map<int, ImageSize> setup_sizes;   // what setup.image_size told, asked once per camera
  std::unique_ptr<Ekf> ekf;
  std::unique_ptr<EstimatorFeed> feed;
  std::unique_ptr<NetworkSmoother> smoother;
  std::unique_ptr<EstimatorFeed> smoother_feed;
  std::vector<OdometryRecord> odometry;
  // Delayed placement: the detection whose robot pose the EKF holds, per camera, and the
  // placement measurement once the camera is calibrated.
  std::map<int, std::size_t> held_detection;
  std::map<int, pipeline_internal::CameraMeasurement> placements;
  std::map<int, std::size_t> placement_detection;
  int dropped_before_start = 0;
  std::set<int> muted;  // MuteCameras
  int muted_detections = 0;
  bool any_event = false;
  std::int64_t t_latest_ns = 0;
  std::int64_t t_last_resolve_ns = 0;
  int num_resolves = 0;
  std::optional<SmootherSummary> last_resolve;
  mutable FilterStatistics stats_view;
};

MappingSession::MappingSession(SessionSetup setup, SessionOptions options)
    : impl_(std::make_unique<Impl>(std::move(setup), std::move(options))) {}

MappingSession::~MappingSession() = default;

void MappingSession::AddOdometry(const OdometryRecord& record) {
  Impl& s = *impl_;
  s.CheckTime(record.t_ns, "odometry");
  if (!std::isfinite(record.increment.x) || !std::isfinite(record.increment.y) ||
      !std::isfinite(record.increment.theta)) {
    throw std::invalid_argument("odometry at " + std::to_string(record.t_ns) +
                                " ns: the increment is not finite");
  }
  OdometryRecord r = record;
  if (!s.feed) {
    r.increment = Pose2{};  // the first record marks the initial pose's time
    s.Start(r.t_ns);
  }
  s.odometry.push_back(r);
  s.feed->Propagate(r);
  if (s.smoother_feed) {
    s.smoother_feed->Propagate(r);
    const double since_s = 1e-9 * static_cast<double>(r.t_ns - s.t_last_resolve_ns);
    if (s.options.resolve_every_s > 0.0 && since_s >= s.options.resolve_every_s) s.Resolve();
  }
}

void MappingSession::AddImage(int cam, std::int64_t t_ns, const GrayImage& image) {
  Impl& s = *impl_;
  if (s.any_event && t_ns < s.t_latest_ns) s.CheckTime(t_ns, "image");  // throws
  if (!s.detector) s.detector = std::make_unique<TagDetector>(s.options.config.pipeline.detector);
  s.image_sizes.try_emplace(cam, ImageSize{image.width, image.height});
  const DetectionResult result = s.detector->Detect(ViewOf(image), cam, t_ns, s.setup.target.get());
  AddDetections(result.observation);
}

void MappingSession::AddDetections(const ImageObservation& observation) {
  Impl& s = *impl_;
  s.CheckTime(observation.t_ns, "detections");
  s.CheckInsideImage(observation);
  const int cam = observation.cam;
  if (s.muted.count(cam) != 0) {
    ++s.muted_detections;
    return;
  }
  const CameraTracker::Step step = s.tracker.Add(observation);
  const bool delayed = s.options.config.pipeline.delayed_camera_placement;
  if (step.first_pose_sighting && delayed && s.feed) {
    s.feed->Hold(cam, observation.t_ns);
    if (s.feed->Holds(cam)) s.held_detection[cam] = step.detection;
  }
  if (step.calibrated_now && step.placement) {
    s.placements[cam] = *step.placement;
    s.placement_detection[cam] = step.placement_detection;
  }
  if (s.feed && s.feed->Holds(cam)) {
    // The held pose places the camera only if the sighting it was taken at is the placement's;
    // a refused camera will not be placed at all.
    const bool refused = s.tracker.Status(cam).state == CameraState::kRefused;
    const bool mismatch = step.calibrated_now &&
                          (!step.placement || step.placement_detection != s.held_detection.at(cam));
    if (refused || mismatch) s.feed->Release(cam);
  }
  if (step.measurement) s.Measure(step);
}

void MappingSession::RequestSolve() { impl_->Resolve(); }

void MappingSession::MuteCameras(std::set<int> cams) { impl_->muted = std::move(cams); }

int MappingSession::MutedDetections() const { return impl_->muted_detections; }

bool MappingSession::Started() const { return impl_->feed != nullptr; }

std::int64_t MappingSession::TimeNs() const { return impl_->t_latest_ns; }

const Estimator& MappingSession::Filter() const {
  if (!impl_->ekf) throw std::logic_error("MappingSession: no odometry yet");
  return *impl_->ekf;
}

const Estimator* MappingSession::LiveSmoother() const { return impl_->smoother.get(); }

const Estimator& MappingSession::Belief(bool smoother) const {
  if (!smoother) return Filter();
  if (!impl_->smoother) {
    throw std::logic_error("MappingSession: no live smoother (SessionOptions::live_smoother)");
  }
  return *impl_->smoother;
}

CameraStatus MappingSession::Camera(int cam) const {
  const Impl& s = *impl_;
  CameraStatus status = s.tracker.Status(cam);
  if (!s.feed) return status;
  const auto failed = s.feed->statistics().failed_cameras.find(cam);
  if (failed != s.feed->statistics().failed_cameras.end()) {
    status.state = CameraState::kRefused;
    status.message = "the filter would not place it: " + failed->second;
  } else if (s.ekf->HasCamera(cam)) {
    status.state = CameraState::kMapped;
  }
  return status;
}

const CalibrationResult* MappingSession::Calibration(int cam) const {
  const Impl& s = *impl_;
  const std::vector<int> seen = s.tracker.Cameras();
  if (std::find(seen.begin(), seen.end(), cam) == seen.end()) return nullptr;
  const CameraCalibrationOutcome& outcome = s.tracker.Outcome(cam);
  return outcome.calibrated ? &outcome.result : nullptr;
}

std::vector<CameraStatus> MappingSession::Cameras() const {
  std::vector<CameraStatus> out;
  for (int cam : impl_->tracker.Cameras()) out.push_back(Camera(cam));
  return out;
}

const FilterStatistics& MappingSession::FilterStats() const {
  const Impl& s = *impl_;
  s.stats_view = s.feed ? s.feed->statistics() : FilterStatistics{};
  s.stats_view.num_dropped_for_gap += s.dropped_before_start;
  return s.stats_view;
}

int MappingSession::NumResolves() const { return impl_->num_resolves; }

const SmootherSummary* MappingSession::LastResolve() const {
  return impl_->last_resolve ? &*impl_->last_resolve : nullptr;
}

SessionResults MappingSession::Finish(bool smooth, const PipelineProgress& progress) const {
  const Impl& s = *impl_;
  if (!s.feed) throw std::invalid_argument("MappingSession::Finish: no odometry recorded");
  SessionResults out;
  out.run.name = s.setup.name;
  out.run.id = s.setup.dataset_id;
  out.run.initial_pose = s.setup.initial_pose;
  out.run.odometry_noise = s.setup.odometry_noise;
  out.run.pixel_sigma = s.setup.pixel_sigma;
  out.run.odometry = s.odometry;
  out.prepared = s.tracker.FinishedLog();
  out.run.detections = out.prepared.detections;
  for (const auto& [cam, outcome] : out.prepared.calibrations) out.run.cameras.push_back(cam);
  out.ekf = s.feed->Result(s.setup.name, out.prepared.calibrations);
  out.ekf.statistics.num_dropped_for_gap += s.dropped_before_start;
  out.ekf.results.dataset_id = s.setup.dataset_id;
  if (s.options.ekf_joint_camera_covariance) {
    std::vector<int> cams;
    for (const CameraPoseEstimate& camera : out.ekf.results.estimate.cameras) {
      cams.push_back(camera.cam);
    }
    out.ekf_camera_joint_covariance = s.ekf->CamerasCovariance(cams);
  }
  if (s.ekf->HasLinearityProbe()) out.ekf_linearity = s.ekf->LinearityReport();
  if (smooth) {
    const std::vector<CameraMoveReport>& moves = out.ekf.results.camera_moves;
    // The EKF's map as a start holds the moved cameras' new identities: the smoother has none.
    MapEstimate filter_start = out.ekf.results.estimate;
    std::erase_if(filter_start.cameras, [&](const CameraPoseEstimate& c) {
      return std::any_of(moves.begin(), moves.end(),
                         [&](const CameraMoveReport& m) { return m.new_cam == c.cam; });
    });
    if (s.options.config.smoothing.move_test.enabled) {
      // The smoother's own test decides (and reports) its moves, on every detection.
      out.smoother = RunSmoothing(s.pipeline, out.run, out.prepared, *s.setup.target,
                                  s.options.config.smoothing, &filter_start, progress);
    } else {
      out.smoother =
          RunSmoothing(s.pipeline, out.run, WithoutMovedDetections(out.prepared, moves),
                       *s.setup.target, s.options.config.smoothing, &filter_start, progress);
      out.smoother->run.results.camera_moves = moves;
    }
    out.smoother->run.results.dataset_id = s.setup.dataset_id;
  }
  return out;
}

}  // namespace camnet
