#pragma once
// The inverse of the smoother's Fisher information at its current estimate, read out block by
// block (ChainMapCovariance: the whole inverse is never formed). At the true state of a
// simulation, with noise-free measurement models, this is the Cramér–Rao bound of the
// problem; pipeline/cramer_rao.h sets that up. docs/accuracy.md has the derivation.

#include <cstdint>
#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/io/cramer_rao_bound.h"

namespace camnet {

// Every camera's pose (both charts) and intrinsics, and the robot pose at every recorded step
// that is a variable (kEveryStep: all of them), from NetworkSmoother::Information(). With
// `alignment_times` (the times of the trajectory poses an SE(2) alignment onto the truth is
// fitted to: eval/metrics.h uses every pose of the estimate's trajectory), also each camera's
// position after that alignment, to first order; it needs every such pose to be a variable
// (kEveryStep). Throws std::runtime_error when the information is singular (the message says
// which variable), std::invalid_argument when alignment_times has a time before the start or
// between keyframes.
CramerRaoBound InformationBound(NetworkSmoother& smoother,
                                const std::vector<std::int64_t>& alignment_times = {});

}  // namespace camnet
