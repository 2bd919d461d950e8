#pragma once
// The Cramér–Rao bound of a simulated run (`camnet crlb`, `camnet experiment compare --crlb`):
// the smoother's problem as RunSmoothing poses it (the same detections, calibration images
// included, the same cameras, every odometry step a pose, the intrinsics it estimates, the
// first pose holding the world frame), with its Fisher information evaluated at the ground
// truth and inverted block by block (pipeline/information_bound.h).
//
// What the bound assumes is what the simulator does: corner noise Gaussian, independent,
// isotropic, of the dataset's pixel_sigma; odometry noise of the dataset's model, whose
// information is taken at the true increments (the noise-free measurement model: the
// reprojection Jacobian does not depend on the measured pixels, and the odometry weight at the
// truth does not depend on the draw). Priors are not data: kFreeWithPrior is bounded as kFree.
// docs/accuracy.md has the derivation and the measured efficiencies.

#include "camnet/io/cramer_rao_bound.h"
#include "camnet/io/dataset.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/pipeline/smoothing.h"
#include "camnet/target/target_model.h"

namespace camnet {

// `prepared` must come from pipeline.Prepare on this dataset (it decides which cameras are
// mapped and which detections measure them). The bound includes each camera's position after
// the SE(2) alignment of the trajectory (every odometry time) onto the truth, as
// eval/metrics.h aligns. Throws std::invalid_argument when the dataset has no ground truth or
// its robot poses are not at the odometry times, or the smoother is not in corner mode with
// every step a pose; std::runtime_error when the information is singular or a corner lies
// behind its camera at the truth.
CramerRaoBound ComputeCramerRaoBound(const MappingPipeline& pipeline, const Dataset& dataset,
                                     const PreparedRun& prepared, const TargetModel& target,
                                     const SmoothingOptions& options);

}  // namespace camnet
