#pragma once
// Filter against smoother on one simulated run (`camnet compare`): both maps' metrics against
// the ground truth side by side, the intrinsics errors, the smoother's solve, and the ratios,
// as the document compare writes to metrics.json (format "camnet-compare", version 1; keys in
// docs/pipeline.md).

#include <string>

#include "camnet/eval/metrics.h"
#include "camnet/io/dataset.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/pipeline/smoothing.h"

namespace camnet {

struct CompareReport {
  MapMetrics ekf;
  MapMetrics smoother;
  double prepare_seconds = 0.0;  // detection, calibration and measurements
  double ekf_seconds = 0.0;
  double smoother_seconds = 0.0;
};

// `dataset` must have ground truth (std::invalid_argument otherwise) and `outcome` a smoother
// run (RunMapping with smooth).
CompareReport MakeCompareReport(const Dataset& dataset, const MappingOutcome& outcome);

// The metrics.json document (two-space indented, ends with a newline).
std::string CompareReportJson(const Dataset& dataset, const MappingOutcome& outcome,
                              const SmoothingOptions& smoothing, const CompareReport& report);

}  // namespace camnet
