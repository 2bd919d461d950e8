#include "camnet/sim/scenario_runner.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "camnet/core/limits.h"
#include "camnet/target/target_config.h"
#include "camnet/world/motion.h"
#include "camnet/world/visibility.h"

namespace camnet {

int CalibrationStation(const WorldCamera& camera, const std::vector<Pose2>& lap_poses,
                       double target_centre_height) {
  const Eigen::Isometry3d T_cam_world = camera.T_world_cam.inverse(Eigen::Isometry);
  const Eigen::Vector2d principal(camera.camera.cx(), camera.camera.cy());
  int best = -1;
  double best_distance = 0.0;
  bool in_first_pass = false;
  for (std::size_t i = 0; i < lap_poses.size(); ++i) {
    const Eigen::Vector3d p_cam =
        T_cam_world * Eigen::Vector3d(lap_poses[i].x, lap_poses[i].y, target_centre_height);
    Eigen::Vector2d uv;
    const bool in_view = ProjectIntoImage(camera.camera, p_cam, 0.0, &uv);
    if (!in_view) {
      // Only the first pass counts: calibration happens at the first meeting.
      if (in_first_pass) break;
      continue;
    }
    in_first_pass = true;
    const double distance = (uv - principal).norm();
    if (best < 0 || distance < best_distance) {
      best = static_cast<int>(i);
      best_distance = distance;
    }
  }
  return best;
}

ScenarioRun RunScenario(const Scenario& scenario, std::uint64_t seed,
                        const std::function<void(double)>& progress) {
  const TargetModel target = LoadTarget(scenario.target_config);
  Simulator sim(scenario.cameras, target, scenario.options, scenario.start, seed,
                scenario.floor_plan);
  const auto [lo, hi] = target.ExtentInRobot();
  const double centre_height = (lo.z() + hi.z()) / 2;
  const double step_length = scenario.options.motion.step_length_m;

  const std::string where = "scenario '" + scenario.name + "' (" + scenario.source.string() + ")";
  std::vector<Pose2> first_lap;
  try {
    first_lap = StepsThroughWaypoints(scenario.start, scenario.lap, step_length);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  std::vector<Pose2> poses;
  Pose2 pose = scenario.start;
  for (const Pose2& step : first_lap) {
    pose = Compose(pose, step);
    poses.push_back(pose);
  }
  std::map<int, std::vector<int>> cameras_at_step;
  for (const WorldCamera& camera : scenario.cameras) {
    const int station = CalibrationStation(camera, poses, centre_height);
    if (station < 0) {
      throw std::runtime_error("scenario '" + scenario.name + "': camera " +
                               std::to_string(camera.id) + " never sees the route");
    }
    cameras_at_step[station].push_back(camera.id);
  }

  const double total_steps = static_cast<double>(first_lap.size()) * scenario.laps;
  if (total_steps > static_cast<double>(limits::kMaxSimulationSteps)) {
    throw std::invalid_argument(
        "scenario '" + scenario.name + "' (" + scenario.source.string() +
        "): " + std::to_string(scenario.laps) + " laps of " + std::to_string(first_lap.size()) +
        " steps are more than the " + std::to_string(limits::kMaxSimulationSteps) +
        " odometry steps one simulated run may have: fewer laps or a longer step_length_m");
  }
  double done = 0.0;
  std::vector<std::int64_t> lap_end_ns;
  for (int lap = 0; lap < scenario.laps; ++lap) {
    const std::vector<Pose2> steps =
        lap == 0 ? first_lap : StepsThroughWaypoints(sim.pose(), scenario.lap, step_length);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      sim.Step(steps[i]);
      if (lap == 0) {
        const auto it = cameras_at_step.find(static_cast<int>(i));
        if (it != cameras_at_step.end()) {
          for (int cam : it->second) sim.Calibrate(cam);
        }
      }
      done += 1.0;
      if (progress) progress(std::min(1.0, done / total_steps));
    }
    lap_end_ns.push_back(sim.time_ns());
  }
  ScenarioRun run;
  run.lap_end_ns = std::move(lap_end_ns);
  run.dataset = sim.MakeDataset(scenario.name, scenario.target_config);
  run.images = sim.images();
  run.summary = sim.Summary();
  run.camera_moves = sim.applied_moves();
  run.outlier_tags = sim.outlier_tags();
  return run;
}

}  // namespace camnet
