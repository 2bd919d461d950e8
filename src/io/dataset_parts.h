#pragma once
// The pieces of a dataset folder, each as "text of the file" and "read the
// file", so the writer and the reader share one description per file.

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "camnet/io/dataset.h"

namespace camnet::dataset_parts {

// Row counts stored in dataset.yaml so truncation is detectable.
struct Counts {
  std::size_t odometry_records = 0;
  std::map<int, std::size_t> images;  // per camera id
  std::optional<std::size_t> detection_rows;
  std::optional<std::size_t> groundtruth_poses;
  std::optional<std::size_t> groundtruth_cameras;
};

std::string DatasetYamlText(const Dataset& d, const Counts& counts);
// Fills name, version, initial_pose, odometry_noise, pixel_sigma, cameras and
// calibration of `d`, and `counts`. Throws ConfigError.
void ReadDatasetYaml(const std::filesystem::path& file, Dataset* d, Counts* counts);

std::string RobotCsvText(const std::vector<StampedPose2>& poses);
std::string RobotTumText(const std::vector<StampedPose2>& poses);
std::string CamerasYamlText(const std::vector<CameraTruth>& cameras);
std::vector<StampedPose2> ReadRobotCsv(const std::filesystem::path& file);
// TUM poses must be planar (z = 0, rotation about z): anything else is an error.
std::vector<StampedPose2> ReadRobotTum(const std::filesystem::path& file);
std::vector<CameraTruth> ReadCamerasYaml(const std::filesystem::path& file);

// "[a, b, c]" with FormatDouble.
std::string YamlNumbers(const std::vector<double>& values);

}  // namespace camnet::dataset_parts
