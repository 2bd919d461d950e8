#pragma once
// A recorded (or simulated) run on disk, EuRoC/ASL-like (docs/design.md, Data), format
// version 1:
//
//   <dir>/dataset.yaml          version, name, contents, target, initial pose, noise
//   <dir>/target.yaml           the target the robot carried (camnet/target/target_config.h)
//   <dir>/odometry.csv          #t_ns,dx,dy,dtheta        increment since the previous row
//   <dir>/cam<i>/data.csv       #timestamp [ns],filename  (EuRoC camera layout)
//   <dir>/cam<i>/data/<t_ns>.png
//   <dir>/detections.csv        #cam,t_ns,tag_id,corner,u,v   (optional; OpenCV pixels)
//   <dir>/groundtruth/robot.csv      #t_ns,x,y,theta  (exact; optional)
//   <dir>/groundtruth/robot.tum      t x y z qx qy qz qw (t in seconds, for evo; same poses)
//   <dir>/groundtruth/cameras.yaml   per camera T_world_cam and intrinsics (optional)
//
// dataset.yaml also records how many rows every file has, so a file cut short
// at a line boundary is reported as truncated, not silently read.
//
// Simulated datasets (camnet simulate) have an odometry record at every image
// time (a zero increment while the robot stands still), so the robot pose of
// an image is the pose after the odometry record with the same t_ns.
//
// Doubles are written with 17 significant digits, so a write -> read round
// trip reproduces every value bit for bit. TUM times are seconds by
// convention; they are written as exact decimals ("<s>.<9 digits>") so the
// nanosecond stamp survives too.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/core/image_observation.h"
#include "camnet/core/odometry_record.h"
#include "camnet/core/stamped_pose.h"
#include "camnet/geometry/pose2.h"
#include "camnet/odometry/odometry_model.h"

namespace camnet {

inline constexpr int kDatasetFormatVersion = 1;

struct ImageRecord {
  std::int64_t t_ns = 0;
  std::string file;  // relative to cam<i>/data/
};

struct CameraTruth {
  int cam = 0;
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  CameraModel camera;
};

struct GroundTruth {
  std::vector<StampedPose2> robot;   // time-ordered
  std::vector<CameraTruth> cameras;  // ordered by cam id

  // The camera with this id, or nullptr.
  const CameraTruth* FindCamera(int cam) const;
};

// A stretch of the run in which the robot performed a local calibration
// manoeuvre in front of one camera: the images that camera took in
// [t_begin_ns, t_end_ns] are its calibration set.
struct CalibrationSegment {
  int cam = 0;
  std::string manoeuvre;  // e.g. "rotation" (camnet/sim/manoeuvre.h names)
  std::int64_t t_begin_ns = 0;
  std::int64_t t_end_ns = 0;  // inclusive
};

struct Dataset {
  std::string name;
  // The folder's identity (camnet/io/dataset_identity.h), set by ReadDataset; empty for a
  // dataset made in memory. Results record it, and `camnet eval` checks it.
  std::string id;
  int version = kDatasetFormatVersion;
  // The target YAML. ReadDataset sets it to dir/target.yaml; WriteDataset
  // copies the file it names to dir/target.yaml.
  std::filesystem::path target_config;
  Pose2 initial_pose;            // robot pose at the first odometry time: fixes the world frame
  OdometryNoise odometry_noise;  // the model the data was made with (used by estimators)
  double pixel_sigma = 0.3;      // corner noise of the detections (px), if known
  std::vector<int> cameras;      // camera ids present (cam<i>), ascending
  std::vector<OdometryRecord> odometry;                     // time-ordered
  std::map<int, std::vector<ImageRecord>> images;           // per camera; may be empty (no images)
  std::optional<std::vector<ImageObservation>> detections;  // detections.csv, time-ordered
  std::optional<GroundTruth> groundtruth;
  std::vector<CalibrationSegment> calibration;  // time-ordered; empty if unknown
};

// Reads a dataset folder. Throws ConfigError "file:line: what is wrong" for a
// missing, malformed or truncated file, a version it does not know, or data
// that contradicts itself (times going backwards, unknown cameras, a detected
// corner outside its camera's image, images whose size is not the ground
// truth's, ...).
Dataset ReadDataset(const std::filesystem::path& dir);

// Creates `dir` (and parents) and writes every part of `d` that is present.
// Each file is written to a temporary name and renamed, so a crash never
// leaves a half-written file under the final name. Throws
// std::invalid_argument for an inconsistent dataset and std::runtime_error
// for I/O failures.
void WriteDataset(const std::filesystem::path& dir, const Dataset& d);

// detections.csv alone: one row per corner, "#cam,t_ns,tag_id,corner,u,v".
// Observations are written in the given order; tags in the order they appear.
// An ImageObservation with no tags leaves no row (it is not recoverable).
void WriteDetectionsCsv(const std::filesystem::path& file,
                        const std::vector<ImageObservation>& observations);
// Groups rows back into one ImageObservation per (cam, t_ns) and one tag per
// id, in file order. Throws ConfigError for malformed rows, a tag without all
// four corners, or a repeated corner. (The overload of camnet/io/dataset_layout.h
// checks the corners against the images' sizes too.)
std::vector<ImageObservation> ReadDetectionsCsv(const std::filesystem::path& file);

}  // namespace camnet
