#pragma once
// The back-ends `camnet map --backend NAME` can run, built behind the Estimator seam so the
// pipeline never knows which one it drives. Adding one (the smoother) means a new enumerator,
// its name in BackendNames, and a case in MakeEstimator.

#include <memory>
#include <string>
#include <vector>

#include "camnet/estimation/ekf/ekf_options.h"
#include "camnet/estimation/estimator.h"
#include "camnet/io/dataset.h"

namespace camnet {

enum class Backend {
  kEkf,  // the paper's 6-DOF EKF (camnet/estimation/ekf/ekf.h)
};

// The names accepted by ParseBackend, in enumerator order: {"ekf"}.
const std::vector<std::string>& BackendNames();
std::string BackendName(Backend backend);
// Throws std::invalid_argument listing the known names.
Backend ParseBackend(const std::string& name);

struct BackendOptions {
  EkfOptions ekf;
};

// A back-end at the dataset's initial pose and time (InitialTimeNs) with zero robot
// covariance: the first pose fixes the world frame, for the estimate and the ground truth alike.
std::unique_ptr<Estimator> MakeEstimator(Backend backend, const Dataset& dataset,
                                         const BackendOptions& options);

}  // namespace camnet
