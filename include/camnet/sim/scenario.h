#pragma once
// A simulation scenario from YAML (config/office.yaml is the annotated
// example): the world (explicit cameras and waypoints, a random camera graph,
// or a floor plan with cameras at nodes), the robot's route, and every noise
// and policy setting. Every key is checked (unknown keys are errors) and a
// bad file throws ConfigError "file:line:col: what is wrong".
//
//   name: office
//   seed: 1                      # default run seed (camnet simulate --seed overrides)
//   target: target_paper.yaml    # relative to the scenario file
//   odometry_noise: {k_d: 4.0e-4, k_r: 7.76e-4, k_drift: 3.05e-4}
//   observation: {pixel_sigma, max_view_angle_deg, image_margin_px, min_tag_side_px,
//                 min_tags, every_n_steps, max_per_pass}
//   motion: {step_length_m, speed_mps, turn_rate_deg_s, image_interval_s}
//   calibration: {manoeuvre, images, images_per_stop, square_side_m, translation_span_m,
//                 min_tags_per_panel}
//   world:                       # one of
//     type: waypoints            #   cameras: [...] listed, route: {laps, waypoints}
//     type: random_graph         #   graph: delaunay|complete, nodes, extent, min_spacing, seed
//     type: floor_plan           #   image, metres_per_pixel, origin, robot_radius, threshold,
//                                #   coarsen (merge k x k pixels, a wall if any is),
//                                #   nodes: [[x, y], ...] or random_nodes: {count,
//                                #   min_spacing, min_clearance, seed, region: [x, y] (the
//                                #   nodes are reachable from this point)}, graph, seed
//   camera_defaults: {resolution, intrinsics: [fx, fy, cx, cy], distortion: [k1 k2 p1 p2 k3]}
//   cameras: [{id, position, look_at, roll_deg, resolution, intrinsics, distortion}]
//   camera_placement: {height: [lo, hi], standoff: [lo, hi]}   # generated worlds
//   start: [x, y, heading_deg]   # waypoints worlds
//   route: {laps: 3, waypoints: [[x, y], ...]}   or   {laps: 1, visit: all | [node ids]}
//   render: {...}                # camnet/sim/render_config.h
//   faults: {...}                # injected outliers and faults, camnet/sim/faults.h (none)
//
// The world (nodes, camera poses, lenses) depends on the file only, never on
// the run seed: --seed changes the noise, not the building.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camnet/sim/render_options.h"
#include "camnet/sim/simulator.h"
#include "camnet/world/camera_graph.h"
#include "camnet/world/floor_plan.h"
#include "camnet/world/world_camera.h"

namespace camnet {

struct Scenario {
  std::string name;
  std::filesystem::path source;         // the YAML file
  std::filesystem::path target_config;  // resolved target YAML
  std::uint64_t seed = 0;
  SimulatorOptions options;
  std::vector<WorldCamera> cameras;  // ascending ids
  Pose2 start;
  std::vector<Eigen::Vector2d> lap;  // waypoints of one lap, driven `laps` times from `start`
  int laps = 1;
  std::shared_ptr<const FloorPlan> floor_plan;  // walls (occlusion), null if none
  std::optional<CameraGraph> graph;             // generated worlds: camera i sits at node i
  RenderOptions render;
  // Every file the scenario was read from (the YAML, the target, a floor plan image): what a
  // command running it must not overwrite.
  std::vector<std::filesystem::path> inputs;
};

// Throws ConfigError for any problem in the file (the target file included).
Scenario LoadScenario(const std::filesystem::path& yaml);
// The same from text: `source_name` names it in messages, and its relative paths (target,
// floor plan image) are relative to `base_dir`.
Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const std::filesystem::path& base_dir);
// A file holding a `faults:` section's keys alone (src/sim/scenario_faults.cpp), checked against
// the scenario's cameras; it replaces scenario->options.faults and is added to its inputs.
void LoadFaults(const std::filesystem::path& yaml, Scenario* scenario);

}  // namespace camnet
