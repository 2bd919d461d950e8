// Back-end names and construction (camnet/pipeline/backend.h).

#include "camnet/pipeline/backend.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/pipeline/ekf_ground_truth.h"
#include "camnet/pipeline/mapping_pipeline.h"

namespace camnet {

const std::vector<std::string>& BackendNames() {
  static const std::vector<std::string> kNames = {"ekf", "smoother"};
  return kNames;
}

std::string BackendName(Backend backend) {
  switch (backend) {
    case Backend::kEkf:
      return "ekf";
    case Backend::kSmoother:
      return "smoother";
  }
  throw std::invalid_argument("BackendName: unknown backend");
}

Backend ParseBackend(const std::string& name) {
  if (name == "ekf") return Backend::kEkf;
  if (name == "smoother") return Backend::kSmoother;
  std::string known;
  for (const std::string& n : BackendNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown backend '" + name + "' (known: " + known + ")");
}

std::vector<Backend> ParseBackendList(const std::string& list) {
  std::vector<Backend> backends;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const std::vector<Backend> next = name == "both"
                                          ? std::vector<Backend>{Backend::kEkf, Backend::kSmoother}
                                          : std::vector<Backend>{ParseBackend(name)};
    for (Backend b : next) {
      if (std::find(backends.begin(), backends.end(), b) != backends.end()) {
        throw std::invalid_argument("back-end '" + BackendName(b) + "' named twice in '" + list +
                                    "'");
      }
      backends.push_back(b);
    }
  }
  if (backends.empty()) throw std::invalid_argument("no back-end named in '" + list + "'");
  return backends;
}

std::unique_ptr<Estimator> MakeEstimator(Backend backend, const Dataset& dataset,
                                         const BackendOptions& options) {
  const std::int64_t t0 = InitialTimeNs(dataset);
  switch (backend) {
    case Backend::kEkf: {
      auto ekf = std::make_unique<Ekf>(dataset.initial_pose, Mat3::Zero(), t0, options.ekf);
      if (options.ekf.truth_jacobians) {
        if (!dataset.groundtruth) {
          throw std::invalid_argument(
              "the ideal EKF (ekf truth_jacobians) needs the dataset's ground truth, and " +
              dataset.name + " has none");
        }
        ekf->SetTruth(EkfTruthFromGroundTruth(*dataset.groundtruth));
      }
      return ekf;
    }
    case Backend::kSmoother:
      throw std::invalid_argument(
          "the smoother is an offline pass over the whole run: use RunSmoothing "
          "(camnet/pipeline/smoothing.h)");
  }
  throw std::invalid_argument("MakeEstimator: unknown backend");
}

}  // namespace camnet
