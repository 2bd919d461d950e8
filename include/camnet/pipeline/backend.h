#pragma once
// The back-ends `camnet map --backend NAME` can run, built behind the Estimator seam so the
// pipeline never knows which one it drives. The filter runs through MakeEstimator and
// MappingPipeline::Filter; the smoother is an offline pass over the whole run and runs through
// RunSmoothing (camnet/pipeline/smoothing.h), which drives the same Filter loop.

#include <memory>
#include <string>
#include <vector>

#include "camnet/estimation/ekf/ekf_options.h"
#include "camnet/estimation/estimator.h"
#include "camnet/io/dataset.h"

namespace camnet {

enum class Backend {
  kEkf,       // the paper's 6-DOF EKF (camnet/estimation/ekf/ekf.h)
  kSmoother,  // the camera-network smoother (camnet/estimation/smoother/network_smoother.h)
};

// The names accepted by ParseBackend, in enumerator order: {"ekf", "smoother"}.
const std::vector<std::string>& BackendNames();
std::string BackendName(Backend backend);
// Throws std::invalid_argument listing the known names.
Backend ParseBackend(const std::string& name);
// A comma-separated list of names, where "both" stands for ekf,smoother. Throws
// std::invalid_argument for an unknown or repeated name, or an empty list.
std::vector<Backend> ParseBackendList(const std::string& list);

struct BackendOptions {
  EkfOptions ekf;
};

// A filter back-end (kEkf) at the dataset's initial pose and time (InitialTimeNs) with zero robot
// covariance: the first pose fixes the world frame, for the estimate and the ground truth alike.
// kSmoother throws std::invalid_argument: it needs the whole run (RunSmoothing). With
// options.ekf.truth_jacobians (the ideal EKF) the EKF linearizes at the dataset's ground truth;
// a dataset without one throws std::invalid_argument.
std::unique_ptr<Estimator> MakeEstimator(Backend backend, const Dataset& dataset,
                                         const BackendOptions& options);

}  // namespace camnet
