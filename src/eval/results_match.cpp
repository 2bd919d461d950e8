#include "camnet/eval/results_match.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "camnet/config/config_error.h"

namespace camnet {
namespace {

std::string Seconds(std::int64_t t_ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", static_cast<double>(t_ns) * 1e-9);
  return text;
}

std::string Span(std::int64_t first_ns, std::int64_t last_ns) {
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
  std::string text = "[";
  text += Seconds(first_ns);
  text += ", ";
  text += Seconds(last_ns);
  text += "] s";
  return text;
}

}  // namespace

std::string CheckResultsMatchDataset(const Dataset& dataset,
                                     const std::filesystem::path& dataset_dir,
                                     const MappingResults& results,
                                     const std::filesystem::path& results_dir) {
  const std::string results_name = "results folder '" + results_dir.string() + "'";
  const std::string dataset_name = "dataset '" + dataset_dir.string() + "'";
  std::string warning;
  if (!results.dataset_id.empty()) {
    if (results.dataset_id != dataset.id) {
      throw ConfigError(results_name + " was computed from dataset \"" + results.dataset_name +
                        "\" with identity " + results.dataset_id + ", not from " + dataset_name +
                        " (\"" + dataset.name + "\", identity " +
                        (dataset.id.empty() ? "unknown" : dataset.id) +
                        "): score it against the dataset it was mapped from");
    }
  } else {
    if (results.dataset_name != dataset.name) {
      throw ConfigError(results_name + " was computed from dataset \"" + results.dataset_name +
                        "\", not from " + dataset_name + " (\"" + dataset.name + "\")");
    }
    warning = results_name +
              " records no dataset identity (dataset_id in cameras.yaml): only the dataset "
              "names could be compared";
  }
  if (!dataset.groundtruth || dataset.groundtruth->robot.empty()) return warning;
  const std::vector<StampedPose2>& truth = dataset.groundtruth->robot;
  const std::vector<StampedPose2>& run = results.estimate.trajectory;
  if (run.empty()) return warning;
  const std::int64_t first = std::max(truth.front().t_ns, run.front().t_ns);
  const std::int64_t last = std::min(truth.back().t_ns, run.back().t_ns);
  if (first > last) {
    throw ConfigError("the ground truth of " + dataset_name + " spans " +
                      Span(truth.front().t_ns, truth.back().t_ns) + ", the trajectory of " +
                      results_name + " " + Span(run.front().t_ns, run.back().t_ns) +
                      ": they do not overlap in time");
  }
  if (first > run.front().t_ns || last < run.back().t_ns) {
    if (!warning.empty()) warning += "; ";
    warning += "the ground truth covers only " + Span(first, last) + " of the run's " +
               Span(run.front().t_ns, run.back().t_ns) + ": poses outside it are not scored";
  }
  return warning;
}

}  // namespace camnet
