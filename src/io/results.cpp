// A results folder as a whole (camnet/io/results.h): consistency checks, the writer and reader
// that put the parts together.

#include "camnet/io/results.h"

#include <cmath>
#include <stdexcept>

#include "camnet/config/config_node.h"
#include "camnet/io/tum.h"
#include "io/results_checks.h"

namespace camnet {

MapEstimate MapEstimateFromTruth(const GroundTruth& truth) {
  MapEstimate estimate;
  estimate.source = "truth";
  estimate.trajectory = truth.robot;
  if (!truth.robot.empty()) {
    estimate.final_robot.t_ns = truth.robot.back().t_ns;
    estimate.final_robot.pose = truth.robot.back().pose;
  }
  for (const CameraTruth& camera : truth.cameras) {
    CameraPoseEstimate c;
    c.cam = camera.cam;
    c.T_world_cam = camera.T_world_cam;
    estimate.cameras.push_back(c);
  }
  return estimate;
}

const CameraPoseEstimate* MapEstimate::FindCamera(int cam) const {
  for (const CameraPoseEstimate& c : cameras) {
    if (c.cam == cam) return &c;
  }
  return nullptr;
}

namespace results_checks {

void CheckMapEstimate(const MapEstimate& map, const std::string& where) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(where + ": " + what); };
  if (map.trajectory.empty()) fail("the trajectory is empty");
  for (std::size_t i = 1; i < map.trajectory.size(); ++i) {
    if (map.trajectory[i].t_ns <= map.trajectory[i - 1].t_ns) {
      fail("trajectory times do not increase at t_ns " + std::to_string(map.trajectory[i].t_ns));
    }
  }
  if (map.final_robot.t_ns != map.trajectory.back().t_ns) {
    fail("final_robot.t_ns " + std::to_string(map.final_robot.t_ns) +
         " is not the last trajectory time " + std::to_string(map.trajectory.back().t_ns));
  }
  const Pose2& p = map.final_robot.pose;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
    fail("final robot pose is not finite");
  }
  if (const std::string problem = CovarianceProblem<3>(map.final_robot.covariance);
      !problem.empty()) {
    fail("final robot " + problem);
  }
  for (std::size_t i = 0; i < map.cameras.size(); ++i) {
    const CameraPoseEstimate& c = map.cameras[i];
    const std::string cam = "camera " + std::to_string(c.cam);
    if (i > 0 && c.cam <= map.cameras[i - 1].cam) fail("camera ids must be ascending and unique");
    const Mat3 R = c.T_world_cam.linear();
    if (!c.T_world_cam.matrix().allFinite() ||
        (R.transpose() * R - Mat3::Identity()).norm() > 1e-9 || R.determinant() <= 0) {
      fail(cam + ": T_world_cam is not a rigid transform");
    }
    if (const std::string problem = CovarianceProblem<6>(c.covariance); !problem.empty()) {
      fail(cam + ": " + problem);
    }
    if (c.num_accepted < 0 || c.num_rejected < 0) fail(cam + ": negative detection counts");
  }
}

}  // namespace results_checks

void WriteMappingResults(const std::filesystem::path& dir, const MappingResults& results) {
  namespace rf = results_files;
  results_checks::CheckMapEstimate(results.estimate, "WriteMappingResults: estimate");
  if (results.dead_reckoning) {
    results_checks::CheckMapEstimate(*results.dead_reckoning,
                                     "WriteMappingResults: dead reckoning");
  }
  std::filesystem::create_directories(dir);
  WriteTumTrajectory(dir / rf::kTrajectoryTum, results.estimate.trajectory);
  WriteMapYaml(dir / rf::kCamerasYaml, results.estimate, results.dataset_name, rf::kIntrinsicsDir,
               results.dataset_id);
  WriteInnovationsCsv(dir / rf::kInnovationsCsv, results.innovations);
  WriteCameraMovesCsv(dir / rf::kCameraMovesCsv, results.camera_moves);
  if (results.dead_reckoning) {
    WriteTumTrajectory(dir / rf::kDeadReckoningTum, results.dead_reckoning->trajectory);
    WriteMapYaml(dir / rf::kDeadReckoningCamerasYaml, *results.dead_reckoning, results.dataset_name,
                 rf::kDeadReckoningIntrinsicsDir, results.dataset_id);
  }
}

namespace {

MapEstimate ReadMap(const std::filesystem::path& tum, const std::filesystem::path& yaml,
                    std::string* dataset_name, std::string* dataset_id) {
  MapEstimate map = ReadMapYaml(yaml, dataset_name, dataset_id);
  map.trajectory = ReadTumTrajectory2D(tum);
  if (map.trajectory.empty()) throw ConfigError(tum.string() + ": the trajectory is empty");
  if (map.trajectory.back().t_ns != map.final_robot.t_ns) {
    throw ConfigError(yaml.string() + ": robot.t_ns " + std::to_string(map.final_robot.t_ns) +
                      " is not the last time of " + tum.filename().string() + " (" +
                      std::to_string(map.trajectory.back().t_ns) + ")");
  }
  return map;
}

}  // namespace

MappingResults ReadMappingResults(const std::filesystem::path& dir) {
  namespace rf = results_files;
  MappingResults results;
  results.estimate = ReadMap(dir / rf::kTrajectoryTum, dir / rf::kCamerasYaml,
                             &results.dataset_name, &results.dataset_id);
  if (std::filesystem::exists(dir / rf::kDeadReckoningTum) ||
      std::filesystem::exists(dir / rf::kDeadReckoningCamerasYaml)) {
    results.dead_reckoning =
        ReadMap(dir / rf::kDeadReckoningTum, dir / rf::kDeadReckoningCamerasYaml, nullptr, nullptr);
  }
  if (std::filesystem::exists(dir / rf::kInnovationsCsv)) {
    results.innovations = ReadInnovationsCsv(dir / rf::kInnovationsCsv);
  }
  if (std::filesystem::exists(dir / rf::kCameraMovesCsv)) {
    results.camera_moves = ReadCameraMovesCsv(dir / rf::kCameraMovesCsv);
  }
  return results;
}

std::vector<std::filesystem::path> MappingResultsInputs(const std::filesystem::path& dir) {
  namespace rf = results_files;
  return {dir / rf::kTrajectoryTum,
          dir / rf::kCamerasYaml,
          dir / rf::kIntrinsicsDir,
          dir / rf::kInnovationsCsv,
          dir / rf::kCameraMovesCsv,
          dir / rf::kDeadReckoningTum,
          dir / rf::kDeadReckoningCamerasYaml,
          dir / rf::kDeadReckoningIntrinsicsDir};
}

}  // namespace camnet
