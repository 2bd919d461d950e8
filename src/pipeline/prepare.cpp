// Stage 1 of the mapping pipeline: detections, per-camera calibration, and the relative-pose
// measurement of every later detection (camnet/pipeline/mapping_pipeline.h).

#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include "camnet/calib/calibration_data.h"
#include "camnet/calib/pose_estimator.h"
#include "camnet/config/config_node.h"
#include "camnet/detection/batch_detection.h"
#include "camnet/estimation/ekf/relative_pose_model.h"
#include "camnet/geometry/so3.h"
#include "camnet/pipeline/mapping_pipeline.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

fs::path ImagePath(const fs::path& dataset_dir, int cam, const ImageRecord& record) {
  return dataset_dir / ("cam" + std::to_string(cam)) / "data" / record.file;
}

// Width and height from a PNG's IHDR chunk (bytes 16-23, big-endian), which every PNG starts
// with; nothing else of the image is read.
bool PngSize(const fs::path& file, int* width, int* height) {
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 24> h{};
  if (!in.read(reinterpret_cast<char*>(h.data()), h.size())) return false;
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(std::begin(kSignature), std::end(kSignature), h.begin())) return false;
  if (h[12] != 'I' || h[13] != 'H' || h[14] != 'D' || h[15] != 'R') return false;
  auto be32 = [&](int at) {
    return (static_cast<int>(h[at]) << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3];
  };
  *width = be32(16);
  *height = be32(20);
  return *width > 0 && *height > 0;
}

void ImageSize(const Dataset& dataset, const fs::path& dataset_dir, int cam, int* width,
               int* height) {
  const auto images = dataset.images.find(cam);
  if (!dataset_dir.empty() && images != dataset.images.end() && !images->second.empty()) {
    const fs::path file = ImagePath(dataset_dir, cam, images->second.front());
    if (PngSize(file, width, height)) return;
  }
  if (dataset.groundtruth) {
    for (const CameraTruth& truth : dataset.groundtruth->cameras) {
      if (truth.cam == cam) {
        *width = truth.camera.width;
        *height = truth.camera.height;
        return;
      }
    }
  }
  throw std::runtime_error("camera " + std::to_string(cam) +
                           ": image size unknown (no readable PNG and no ground truth)");
}

std::vector<ImageObservation> Detections(const Dataset& dataset, const fs::path& dataset_dir,
                                         const TargetModel& target,
                                         const MappingPipelineOptions& options,
                                         const PipelineProgress& progress, int* num_detected) {
  const bool have_csv = dataset.detections.has_value();
  bool have_images = false;
  for (const auto& [cam, records] : dataset.images) have_images |= !records.empty();
  const bool use_images = options.detection_source == DetectionSource::kImages ||
                          (options.detection_source == DetectionSource::kAuto && !have_csv);
  *num_detected = 0;
  if (!use_images) {
    if (!have_csv) {
      throw ConfigError("dataset '" + dataset.name +
                        "' has no detections.csv (detection_source: dataset)");
    }
    return *dataset.detections;
  }
  if (!have_images || dataset_dir.empty()) {
    throw ConfigError("dataset '" + dataset.name + "' has " +
                      (have_images ? "images but no folder to read them from"
                                   : "neither detections.csv nor images") +
                      ": nothing to detect");
  }
  std::vector<ImageJob> jobs;
  for (const auto& [cam, records] : dataset.images) {
    for (const ImageRecord& r : records)
      jobs.push_back({cam, r.t_ns, ImagePath(dataset_dir, cam, r)});
  }
  DetectionProgress on_progress;
  if (progress) {
    on_progress = [&](std::size_t done, std::size_t total) { progress("detect", done, total); };
  }
  const std::vector<DetectionResult> results =
      DetectImageFiles(jobs, options.detector, &target, options.detection_workers, on_progress);
  *num_detected = static_cast<int>(jobs.size());
  return TimeOrderedObservations(results);
}

int NumTargetCorners(const TargetModel& target, const ImageObservation& observation) {
  return static_cast<int>(MakeTagCalibrationImage(target, observation).NumPoints());
}

CameraCalibrationOutcome CalibrateOne(const Dataset& dataset, const fs::path& dataset_dir,
                                      const TargetModel& target,
                                      const std::vector<ImageObservation>& detections, int cam,
                                      const MappingPipelineOptions& options) {
  CameraCalibrationOutcome outcome;
  outcome.cam = cam;
  for (const ImageObservation& obs : detections) {
    if (obs.cam == cam && NumTargetCorners(target, obs) >= options.min_calibration_points) {
      ++outcome.num_usable_images;
    }
  }
  if (outcome.num_usable_images < options.calibration_images) {
    outcome.message = "only " + std::to_string(outcome.num_usable_images) +
                      " images with >= " + std::to_string(options.min_calibration_points) +
                      " target corners (needs " + std::to_string(options.calibration_images) + ")";
    return outcome;
  }
  int width = 0;
  int height = 0;
  ImageSize(dataset, dataset_dir, cam, &width, &height);
  for (int attempt = 0; attempt < options.max_calibration_attempts; ++attempt) {
    const int num_images = options.calibration_images + attempt * options.calibration_retry_images;
    if (num_images > outcome.num_usable_images) break;
    const CalibrationData data = MakeTagCalibrationData(target, detections, cam, width, height,
                                                        num_images, options.min_calibration_points);
    outcome.attempts = attempt + 1;
    outcome.result = CalibrateCamera(data, options.calibration);
    outcome.message = outcome.result.message;
    if (outcome.result.ok()) {
      outcome.calibrated = true;
      outcome.t_calibrated_ns = data.images.back().t_ns;
      return outcome;
    }
  }
  outcome.message = "calibration refused after " + std::to_string(outcome.attempts) +
                    " attempt(s): " + outcome.message;
  return outcome;
}

// A = d(fitted T_cam_robot [-] z)/d(intrinsics) at the fit z: the pose fit moves with the
// intrinsics as d xi = -(J^T J)^-1 J^T J_K dK, J = d(residuals)/d(dt, dphi) (the same first-order
// model as EstimatePose's intrinsics term, so A Sigma_K A^T is that term).
Eigen::Matrix<double, 6, kNumIntrinsics> PoseIntrinsicsSensitivity(const CameraModel& camera,
                                                                   const TargetModel& target,
                                                                   const ImageObservation& obs,
                                                                   const Pose3& T_cam_robot) {
  Mat6 information = Mat6::Zero();
  Eigen::Matrix<double, 6, kNumIntrinsics> cross = Eigen::Matrix<double, 6, kNumIntrinsics>::Zero();
  const Mat3 R = T_cam_robot.linear();
  for (const PatchView& patch : MakeTagCalibrationImage(target, obs).patches) {
    for (const Eigen::Vector3d& p : patch.points_target) {
      const Vec3 Rp = R * p;
      Eigen::Vector2d uv;
      Eigen::Matrix<double, 2, 3> J_point;
      Eigen::Matrix<double, 2, kNumIntrinsics> J_params;
      if (!camera.Project(Rp + T_cam_robot.translation(), &uv, &J_point, &J_params)) continue;
      Eigen::Matrix<double, 3, 6> J_pose;
      J_pose << Mat3::Identity(), -Hat(Rp);
      const Eigen::Matrix<double, 2, 6> J = J_point * J_pose;
      information += J.transpose() * J;
      cross += J.transpose() * J_params;
    }
  }
  return -information.ldlt().solve(cross);
}

}  // namespace

PreparedRun MappingPipeline::Prepare(const Dataset& dataset, const fs::path& dataset_dir,
                                     const TargetModel& target,
                                     const PipelineProgress& progress) const {
  PreparedRun run;
  auto start = std::chrono::steady_clock::now();
  run.detections =
      Detections(dataset, dataset_dir, target, options_, progress, &run.num_images_detected);
  std::stable_sort(run.detections.begin(), run.detections.end(),
                   [](const ImageObservation& a, const ImageObservation& b) {
                     return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.cam < b.cam;
                   });
  run.detect_seconds = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  std::vector<int> cameras;
  for (const ImageObservation& obs : run.detections) {
    if (std::find(cameras.begin(), cameras.end(), obs.cam) == cameras.end()) {
      cameras.push_back(obs.cam);
    }
  }
  std::sort(cameras.begin(), cameras.end());
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    run.calibrations[cameras[i]] =
        CalibrateOne(dataset, dataset_dir, target, run.detections, cameras[i], options_);
    if (progress) progress("calibrate", i + 1, cameras.size());
  }
  run.calibrate_seconds = SecondsSince(start);

  MeasureDetections(target, &run);
  return run;
}

void MappingPipeline::MeasureDetections(const TargetModel& target, PreparedRun* run) const {
  run->measurements.clear();
  run->measurement_detection.clear();
  run->measurement_shared_covariance.clear();
  run->delayed_placements.clear();
  run->num_pose_failures = 0;
  run->num_before_calibration = 0;
  const auto start = std::chrono::steady_clock::now();
  // Per camera: the options with the calibration's intrinsics covariance (when asked for), and
  // without it, so that the calibration's (shared) part of C_w is known separately.
  std::map<int, PoseEstimateOptions> with_intrinsics;
  for (const auto& [cam, outcome] : run->calibrations) {
    if (!outcome.calibrated) continue;
    PoseEstimateOptions o = options_.pose_estimate;
    if (options_.intrinsics_in_measurement_covariance) {
      o.intrinsics_covariance = outcome.result.intrinsics_covariance;
    }
    with_intrinsics[cam] = o;
  }
  // Returns z (nullopt on failure) and the shared part of its covariance.
  auto measure = [&](const ImageObservation& obs, const CameraCalibrationOutcome& outcome,
                     Mat6* shared) {
    const PoseEstimateOptions& o = with_intrinsics.at(obs.cam);
    std::optional<RelativePoseMeasurement> z =
        EstimateTargetPose(outcome.result.camera, target, obs, o);
    shared->setZero();
    if (z && o.intrinsics_covariance) {
      PoseEstimateOptions pixels_only = o;
      pixels_only.intrinsics_covariance.reset();
      const std::optional<RelativePoseMeasurement> z_pixels =
          EstimateTargetPose(outcome.result.camera, target, obs, pixels_only);
      if (!z_pixels) return std::optional<RelativePoseMeasurement>();
      *shared = z->covariance - z_pixels->covariance;
      *shared = 0.5 * (*shared + shared->transpose()).eval();
    }
    return z;
  };
  // The calibration's error in measurement i is A_i dK. The camera's bias (the EKF's model of
  // it) is the part that the placement measurement's error A_0 dK explains as one constant rigid
  // error of the camera frame, N_i^-1 N_0 A_0 dK in measurement i's tangent; what is left,
  // (A_i - N_i^-1 N_0 A_0) dK, differs from image to image and stays in the per-detection noise:
  // shared_i = C_full - C_pixels - R_i Sigma_K R_i^T with R_i that difference.
  struct Reference {
    Eigen::Matrix<double, 6, kNumIntrinsics> NA;  // N_0 A_0
  };
  std::map<int, Reference> reference;
  auto remove_varying_part = [&](const ImageObservation& obs,
                                 const CameraCalibrationOutcome& outcome,
                                 const RelativePoseMeasurement& z, Mat6* shared) {
    const Eigen::Matrix<double, 6, kNumIntrinsics> A =
        PoseIntrinsicsSensitivity(outcome.result.camera, target, obs, z.T_cam_robot);
    const auto it = reference.find(obs.cam);
    if (it == reference.end()) {
      reference[obs.cam] = Reference{MeasurementTangentToCameraFrameError(z.T_cam_robot) * A};
      return;
    }
    const Eigen::Matrix<double, 6, kNumIntrinsics> R_i =
        A - MeasurementTangentToCameraFrameError(z.T_cam_robot).inverse() * it->second.NA;
    const Mat6 varying = R_i * outcome.result.intrinsics_covariance * R_i.transpose();
    *shared -= 0.5 * (varying + varying.transpose());
  };
  const bool split_shared = options_.intrinsics_in_measurement_covariance;
  for (std::size_t i = 0; i < run->detections.size(); ++i) {
    const ImageObservation& obs = run->detections[i];
    const CameraCalibrationOutcome& outcome = run->calibrations.at(obs.cam);
    if (!outcome.calibrated || obs.tags.empty()) continue;
    // With delayed placement the last calibration image is a measurement too: it ties the
    // robot after the calibration manoeuvre to the camera placed before it.
    const bool measured = options_.delayed_camera_placement ? obs.t_ns >= outcome.t_calibrated_ns
                                                            : obs.t_ns > outcome.t_calibrated_ns;
    if (!measured) {
      ++run->num_before_calibration;
      if (options_.delayed_camera_placement && run->delayed_placements.count(obs.cam) == 0) {
        Mat6 shared;
        if (const auto z = measure(obs, outcome, &shared)) {
          run->delayed_placements[obs.cam] = DelayedPlacement{*z, shared, i};
          if (split_shared) remove_varying_part(obs, outcome, *z, &shared);
        }
      }
      continue;
    }
    Mat6 shared;
    std::optional<RelativePoseMeasurement> z = measure(obs, outcome, &shared);
    if (!z) {
      ++run->num_pose_failures;
      continue;
    }
    if (split_shared) remove_varying_part(obs, outcome, *z, &shared);
    run->measurements.push_back(*z);
    run->measurement_detection.push_back(i);
    run->measurement_shared_covariance.push_back(shared);
  }
  run->measure_seconds = SecondsSince(start);
}

}  // namespace camnet
