#pragma once
// What smoothing.cpp and smoothing_per_pass_solves.cpp share (camnet/pipeline/smoothing.h).

#include "camnet/pipeline/smoothing.h"

namespace camnet::pipeline_internal {

// The preparation the smoother is fed: with options.use_calibration_images, every detection
// of a calibrated camera measured, the calibration images included.
PreparedRun SmootherInput(const MappingPipeline& pipeline, const TargetModel& target,
                          const PreparedRun& prepared, const SmoothingOptions& options);

// RunSmoothing without the move test; with `only_start`, solved from that start alone (a
// start Ceres rejects then throws std::runtime_error).
SmoothingRun RunSmoothingOnce(const MappingPipeline& pipeline, const Dataset& dataset,
                              const PreparedRun& prepared, const TargetModel& target,
                              const SmoothingOptions& options, const MapEstimate* filter_estimate,
                              const PipelineProgress& progress,
                              const MapEstimate* only_start = nullptr);

// RunSmoothing with options.move_test.enabled.
SmoothingRun RunSmoothingWithMoveTest(const MappingPipeline& pipeline, const Dataset& dataset,
                                      const PreparedRun& prepared, const TargetModel& target,
                                      const SmoothingOptions& options,
                                      const MapEstimate* filter_estimate,
                                      const PipelineProgress& progress);

}  // namespace camnet::pipeline_internal
