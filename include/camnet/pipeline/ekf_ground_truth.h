#pragma once
// A simulated run's ground truth as the true state the ideal EKF linearizes at
// (EkfOptions::truth_jacobians, camnet/estimation/ekf/ekf_truth.h): the robot pose at a time is
// the latest recorded pose at or before it, a camera's pose its T_world_cam. Handed to the EKF
// through SessionOptions::ekf_truth (camnet/pipeline/mapping_session.h) or MakeEstimator.

#include <memory>

#include "camnet/estimation/ekf/ekf_truth.h"
#include "camnet/io/dataset.h"

namespace camnet {

// Keeps a copy of `truth`. Its RobotAt and CameraPose throw std::out_of_range for a time
// before the first pose and for a camera the truth does not have.
std::shared_ptr<const EkfTruth> EkfTruthFromGroundTruth(GroundTruth truth);

}  // namespace camnet
