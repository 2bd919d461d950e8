#pragma once
// Pieces of the scenario loader shared between its translation units.

#include <random>

#include "camnet/config/config_node.h"
#include "camnet/sim/scenario.h"

namespace camnet::scenario_parts {

// Runs `validate` and turns its std::invalid_argument into a ConfigError at `node`.
template <typename F>
void ValidateAt(const ConfigNode& node, F&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
}

// A lens from {resolution, intrinsics, distortion}, each key optional over `base`.
CameraModel ParseLens(const ConfigNode& node, const CameraModel& base);

// The `faults:` section (camnet/sim/faults.h); camera ids are checked against s->cameras.
void ParseFaults(const ConfigNode& node, Scenario* s);

// world.type random_graph / floor_plan: fills cameras, graph, floor_plan,
// start, lap and laps of `s`. `lens` is the nominal lens (camera_defaults),
// `look_at_height` the target centre's height.
void BuildGeneratedWorld(const ConfigNode& root, const CameraModel& lens, double look_at_height,
                         Scenario* s);

}  // namespace camnet::scenario_parts
