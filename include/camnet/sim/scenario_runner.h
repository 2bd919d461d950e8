#pragma once
// Running a scenario start to finish: drive the lap `laps` times; on the first
// lap, stop at each camera's calibration station (the first-lap pose where the
// target appears closest to the image centre, within the camera's first pass)
// and perform the calibration manoeuvre there.

#include <cstdint>
#include <functional>
#include <vector>

#include "camnet/io/dataset.h"
#include "camnet/sim/observation_source.h"
#include "camnet/sim/scenario.h"

namespace camnet {

struct ScenarioRun {
  Dataset dataset;                         // detections + ground truth, no image files
  std::vector<ObservationRequest> images;  // every image taken (for rendering)
  SimulationSummary summary;
  std::vector<std::int64_t> lap_end_ns;              // time each lap was completed
  std::vector<Simulator::AppliedMove> camera_moves;  // faults.camera_moves as they happened
  int outlier_tags = 0;                              // tags changed by the outlier faults
};

// `progress` (may be empty) is called with the fraction done, 0..1. Throws
// std::runtime_error when a camera's view never meets the route.
ScenarioRun RunScenario(const Scenario& scenario, std::uint64_t seed,
                        const std::function<void(double)>& progress = {});

// The index into `lap_poses` (poses after each step of the first lap) where
// camera `camera` calibrates, or -1 if the target never projects into its
// image from the route.
int CalibrationStation(const WorldCamera& camera, const std::vector<Pose2>& lap_poses,
                       double target_centre_height);

}  // namespace camnet
