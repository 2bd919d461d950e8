#pragma once
// What a mapping run produces, in memory and on disk. `camnet map` writes it, `camnet eval`
// and the experiments read it; the structs carry no back-end types, so the eval library needs
// only io.
//
// A results folder:
//
//   <dir>/trajectory.tum                 robot T_world_robot at every odometry time (TUM, evo)
//   <dir>/cameras.yaml                   final robot pose and every mapped camera's T_world_cam,
//                                        with covariances (below) and its intrinsics file
//   <dir>/intrinsics/cam<i>.yaml         the camera's calibration (OpenCV FileStorage,
//                                        camnet/io/camera_yaml.h)
//   <dir>/innovations.csv                one row per detection handed to the back-end
//   <dir>/camera_moves.csv               cameras found moved, with the evidence (may be empty)
//   <dir>/dead_reckoning.tum             odometry-only robot trajectory
//   <dir>/dead_reckoning_cameras.yaml    cameras placed by their first measurement from the
//                                        odometry-only pose, never updated
//
// Covariances: the robot's is 3x3 in (x, y, theta); a camera's is 6x6 in camnet's box-plus
// tangent (dt, dphi), T [+] xi = (t + dt, Exp(dphi) R), ordered (x, y, z, rx, ry, rz) with dphi
// a world-frame rotation vector (camnet/geometry/pose3.h). The YAML files say so in a comment and
// in their `covariance_convention` key.
//
// Every file is written to a temporary name and renamed, so a crash never leaves half a file.
// Reading a missing or malformed file throws ConfigError "file:line: what is wrong".

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"
#include "camnet/io/camera_yaml.h"
#include "camnet/io/dataset.h"

namespace camnet {

inline constexpr int kResultsFormatVersion = 1;
inline constexpr const char* kCovarianceConvention =
    "box-plus tangent (dt, dphi): T [+] xi = (t + dt, Exp(dphi) R), order x y z rx ry rz";

struct RobotPoseEstimate {
  std::int64_t t_ns = 0;
  Pose2 pose;                      // T_world_robot
  Mat3 covariance = Mat3::Zero();  // (x, y, theta)
};

struct CameraPoseEstimate {
  int cam = 0;
  std::int64_t t_added_ns = 0;  // time of the measurement that put the camera in the map
  Pose3 T_world_cam = Pose3::Identity();
  Mat6 covariance = Mat6::Zero();  // box-plus tangent, see above
  int num_accepted = 0;            // detections the back-end used after adding the camera
  int num_rejected = 0;            // detections it gated out
  std::optional<CameraCalibrationFile> intrinsics;
};

// One back-end's (or dead reckoning's) answer.
struct MapEstimate {
  std::string source;                       // "ekf", "dead_reckoning", ...
  std::vector<StampedPose2> trajectory;     // time-ordered, strictly increasing times
  RobotPoseEstimate final_robot;            // the last trajectory pose, with its covariance
  std::vector<CameraPoseEstimate> cameras;  // ascending cam id

  // The camera with this id, or nullptr.
  const CameraPoseEstimate* FindCamera(int cam) const;
};

// What the back-end reported for one detection (the pipeline's copy of ObservationResult).
struct InnovationRecord {
  int cam = 0;
  std::int64_t t_ns = 0;
  bool accepted = false;
  // r^T S^-1 r; NaN when the back-end does not compute innovations online.
  double chi2 = std::numeric_limits<double>::quiet_NaN();
  Vec6 innovation = Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec6 whitened_innovation = Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
};

// A camera the pipeline found moved (camnet/pipeline/pipeline_options.h, move_window): from
// t_detected_ns on its detections are camera new_cam's. The evidence: `gated` of its latest
// `window` innovations were gated out, their median r^T S^-1 r `median_chi2`; t_onset_ns
// is the first gated one of them (when the move showed first). From the smoother's per-pass
// test (camnet/pipeline/smoother_move_test.h) the same columns read: t_onset_ns =
// t_detected_ns = the first measurement of the first pass after the move, window = the
// camera's passes, gated = the index of that pass, median_chi2 = the change-point statistic.
struct CameraMoveReport {
  int cam = 0;
  int new_cam = 0;
  std::int64_t t_onset_ns = 0;
  std::int64_t t_detected_ns = 0;
  int window = 0;
  int gated = 0;
  double median_chi2 = 0.0;
};

struct MappingResults {
  std::string dataset_name;
  // The identity of the dataset the run was computed from (Dataset::id), "" when unknown (a
  // live run without a dataset folder, or a folder written before identities existed).
  std::string dataset_id;
  std::vector<CameraMoveReport> camera_moves;  // written in cameras.yaml (camera_moves:)
  MapEstimate estimate;
  std::optional<MapEstimate> dead_reckoning;
  std::vector<InnovationRecord> innovations;
};

// File names inside a results folder.
namespace results_files {
inline constexpr const char* kTrajectoryTum = "trajectory.tum";
inline constexpr const char* kCamerasYaml = "cameras.yaml";
inline constexpr const char* kIntrinsicsDir = "intrinsics";
inline constexpr const char* kInnovationsCsv = "innovations.csv";
inline constexpr const char* kDeadReckoningTum = "dead_reckoning.tum";
inline constexpr const char* kDeadReckoningCamerasYaml = "dead_reckoning_cameras.yaml";
inline constexpr const char* kDeadReckoningIntrinsicsDir = "dead_reckoning_intrinsics";
inline constexpr const char* kCameraMovesCsv = "camera_moves.csv";
inline constexpr const char* kCameraMovesHeader =
    "#cam,new_cam,t_onset_ns,t_detected_ns,window,gated,median_chi2";
inline constexpr const char* kInnovationsHeader =
    "#cam,t_ns,accepted,chi2,r_x,r_y,r_z,r_rx,r_ry,r_rz,w_0,w_1,w_2,w_3,w_4,w_5";
}  // namespace results_files

// Creates `dir` and writes every file above (the dead-reckoning files only when present).
// Throws std::invalid_argument for inconsistent results (empty trajectory, times not
// increasing, final_robot not at the last trajectory time, non-finite or asymmetric
// covariances, repeated or unordered camera ids) and std::runtime_error for I/O failures.
// The ground truth in an estimate's layout (source "truth", zero covariances): a start for a
// solver in simulation studies, where the truth's optimum is the reference.
MapEstimate MapEstimateFromTruth(const GroundTruth& truth);

void WriteMappingResults(const std::filesystem::path& dir, const MappingResults& results);

// Reads a folder written by WriteMappingResults. trajectory.tum and cameras.yaml are required;
// the dead-reckoning files and innovations.csv are read when present.
MappingResults ReadMappingResults(const std::filesystem::path& dir);
// Every file and folder of `dir` that ReadMappingResults reads (whether present or not): what
// a command that reads a results folder must not overwrite.
std::vector<std::filesystem::path> MappingResultsInputs(const std::filesystem::path& dir);

// The parts on their own. `intrinsics_dir` is relative to the YAML file's folder.
// `dataset_id` is written as the key dataset_id when not empty.
void WriteMapYaml(const std::filesystem::path& path, const MapEstimate& map,
                  const std::string& dataset_name, const std::string& intrinsics_dir,
                  const std::string& dataset_id = "");
// Returns the map without its trajectory (that lives in the TUM file); *dataset_name and
// *dataset_id ("" when the file has none) are set when given.
MapEstimate ReadMapYaml(const std::filesystem::path& path, std::string* dataset_name = nullptr,
                        std::string* dataset_id = nullptr);
void WriteInnovationsCsv(const std::filesystem::path& path,
                         const std::vector<InnovationRecord>& innovations);
std::vector<InnovationRecord> ReadInnovationsCsv(const std::filesystem::path& path);
void WriteCameraMovesCsv(const std::filesystem::path& path,
                         const std::vector<CameraMoveReport>& moves);
std::vector<CameraMoveReport> ReadCameraMovesCsv(const std::filesystem::path& path);

}  // namespace camnet
