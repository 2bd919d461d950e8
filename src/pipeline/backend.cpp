// Back-end names and construction (camnet/pipeline/backend.h).

#include "camnet/pipeline/backend.h"

#include <stdexcept>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/pipeline/mapping_pipeline.h"

namespace camnet {

const std::vector<std::string>& BackendNames() {
  static const std::vector<std::string> kNames = {"ekf"};
  return kNames;
}

std::string BackendName(Backend backend) {
  switch (backend) {
    case Backend::kEkf:
      return "ekf";
  }
  throw std::invalid_argument("BackendName: unknown backend");
}

Backend ParseBackend(const std::string& name) {
  if (name == "ekf") return Backend::kEkf;
  std::string known;
  for (const std::string& n : BackendNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown backend '" + name + "' (known: " + known + ")");
}

std::unique_ptr<Estimator> MakeEstimator(Backend backend, const Dataset& dataset,
                                         const BackendOptions& options) {
  const std::int64_t t0 = InitialTimeNs(dataset);
  switch (backend) {
    case Backend::kEkf:
      return std::make_unique<Ekf>(dataset.initial_pose, Mat3::Zero(), t0, options.ekf);
  }
  throw std::invalid_argument("MakeEstimator: unknown backend");
}

}  // namespace camnet
