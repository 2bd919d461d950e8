#pragma once
// Calibration manoeuvres from the simulator (camnet/sim), for the calib tests and benchmark: one
// fixed camera hung as the sim places them (2.0-2.3 m up, 1.3-1.6 m standoff, pitched down at the
// target), the paper target, the robot performing one of the paper's local paths in front of it,
// and the fast observation path (visibility + Gaussian corner noise per coordinate). Every run
// returns the detections with the true T_cam_robot of each image.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <vector>

#include "camnet/calib/calibration_data.h"
#include "camnet/core/image_observation.h"
#include "camnet/geometry/pose2.h"
#include "camnet/sim/manoeuvre.h"
#include "camnet/sim/simulator.h"
#include "camnet/target/target_config.h"
#include "camnet/target/target_model.h"
#include "camnet/world/camera_placement.h"
#include "camnet/world/world_camera.h"

namespace camnet::testing {

inline constexpr double kPi = 3.14159265358979323846;

inline std::filesystem::path PaperTargetFile() {
  return std::filesystem::path(CAMNET_SOURCE_DIR) / "config" / "target_paper.yaml";
}
inline TargetModel PaperTarget() { return LoadTarget(PaperTargetFile()); }

// A webcam of the office scenario's kind, off-centre and with mild distortion so that nothing is
// recovered by accident from a default.
inline CameraModel TestLens() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 790.0, 786.0, 326.0, 234.0, -0.08, 0.04, 6e-4, -4e-4, 0.0;
  return camera;
}

// The camera 2.15 m up and 1.45 m (horizontally) from the robot's start at the origin, looking
// at the target's centre height: the middle of the simulator's placement ranges (2.2 m from the
// target, ~17 px tags).
inline WorldCamera TestCamera(const CameraModel& lens = TestLens()) {
  WorldCamera camera;
  camera.id = 0;
  camera.T_world_cam = LookAtPose({-1.45, 0.0, 2.15}, {0.0, 0.0, 0.49});
  camera.camera = lens;
  return camera;
}

// The same camera hung lower and nearer (1.7 m up, 1.0 m standoff: 1.55 m from the target,
// ~22 px tags, three panels in view at some headings), where the paper's manoeuvres determine
// the intrinsics to a few tenths of a percent.
inline WorldCamera NearTestCamera(const CameraModel& lens = TestLens()) {
  WorldCamera camera = TestCamera(lens);
  camera.T_world_cam = LookAtPose({-1.0, 0.0, 1.7}, {0.0, 0.0, 0.49});
  return camera;
}

// A camera placed by the simulator's own generator (random height, standoff, azimuth and
// intrinsics jitter), for experiments over many seeds.
inline WorldCamera RandomCamera(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  CameraPlacement placement;
  return PlaceCamera(0, Eigen::Vector2d::Zero(), placement, rng);
}

struct ManoeuvreRun {
  WorldCamera camera;
  std::vector<ImageObservation> observations;  // images with at least one tag, time order
  std::vector<Eigen::Isometry3d> T_cam_robot;  // truth, one per observation
};

// The robot starts at the origin facing the camera's side and performs `path`.
inline ManoeuvreRun RunManoeuvre(const TargetModel& target, LocalPath path,
                                 const WorldCamera& camera, std::uint64_t seed,
                                 double pixel_sigma = 0.3, int num_images = 30) {
  SimulatorOptions options;
  options.calibration_path = path;
  options.calibration.num_images = num_images;
  options.observation.pixel_sigma = pixel_sigma;
  Simulator sim({camera}, target, options, Pose2{0.0, 0.0, 0.0}, seed);
  sim.Calibrate(camera.id);

  std::map<std::int64_t, Pose2> truth;
  for (const ObservationRequest& request : sim.images())
    truth[request.t_ns] = request.T_world_robot;
  ManoeuvreRun run;
  run.camera = camera;
  run.observations = sim.observations();
  for (const ImageObservation& observation : run.observations) {
    run.T_cam_robot.push_back(camera.T_world_cam.inverse() * Lift(truth.at(observation.t_ns)));
  }
  return run;
}

inline CalibrationData ToCalibrationData(const TargetModel& target, const ManoeuvreRun& run) {
  return MakeTagCalibrationData(target, run.observations, run.camera.id, run.camera.camera.width,
                                run.camera.camera.height, 0, 8);
}

}  // namespace camnet::testing
