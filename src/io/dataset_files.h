#pragma once
// File plumbing shared by the dataset reader and writer, and the names of the
// files inside a dataset folder (one place, so reader and writer agree).

#include <filesystem>
#include <string>

namespace camnet::dataset_files {

inline constexpr const char* kDatasetYaml = "dataset.yaml";
inline constexpr const char* kTargetYaml = "target.yaml";
inline constexpr const char* kOdometryCsv = "odometry.csv";
inline constexpr const char* kDetectionsCsv = "detections.csv";
inline constexpr const char* kGroundTruthDir = "groundtruth";
inline constexpr const char* kRobotCsv = "robot.csv";
inline constexpr const char* kRobotTum = "robot.tum";
inline constexpr const char* kCamerasYaml = "cameras.yaml";

inline constexpr const char* kOdometryHeader = "#t_ns,dx,dy,dtheta";
inline constexpr const char* kImagesHeader = "#timestamp [ns],filename";
inline constexpr const char* kDetectionsHeader = "#cam,t_ns,tag_id,corner,u,v";
inline constexpr const char* kRobotCsvHeader = "#t_ns,x,y,theta";
inline constexpr const char* kRobotTumHeader = "# t x y z qx qy qz qw";

// The whole file; throws ConfigError "file: cannot open file" if unreadable.
std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace camnet::dataset_files
