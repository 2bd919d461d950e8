#pragma once
// The EKF linearity probe's numbers over the seeds of `camnet experiment nees --linearity`
// (docs/accuracy.md, "The EKF's inconsistency"): the final NEES split into the linear shadow's
// part and the linearization's (EkfLinearityProbe), per camera and pooled, and the per-update
// nonlinearity whitened by S, grouped by camera and pass (0: the placement's pass, 1: the
// first revisit, ...).

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "camnet/estimation/ekf/ekf_linearity_probe.h"
#include "camnet/experiment/study_statistics.h"

namespace camnet {

// Pooled final NEES of the actual error, the shadow and their difference.
struct NeesSplitSummary {
  PooledNees nees;
  PooledNees shadow;
  PooledNees nonlinear;
  PooledNees propagation;  // the parts of e - e_s by source (EkfNeesSplit)
  PooledNees placement;
  PooledNees update;
  PooledNees placement_and_update;
};

// Updates of one group: means of the whitened sizes (EkfUpdateLinearity).
struct UpdateLinearitySummary {
  int updates = 0;
  int accepted = 0;
  double innovation_chi2 = 0.0;  // mean over all updates of the group
  double linear_chi2 = 0.0;
  double nonlinear_chi2 = 0.0;
  double nonlinear_chi2_median = 0.0;
  double shadow_chi2 = 0.0;
  double measurement_chi2 = 0.0;
  double nonlinear_measurement_chi2 = 0.0;  // d^T C^-1 d, mean and median
  double nonlinear_measurement_chi2_median = 0.0;
  double posterior_nonlinear = 0.0;  // mean over the accepted ones
  double heading_error_rms_rad = 0.0;
};

struct LinearityStudySummary {
  std::map<int, NeesSplitSummary> cameras;
  NeesSplitSummary cameras_pooled;
  NeesSplitSummary robot_final;
  // Keyed by (camera, pass) with the pass capped at 3 ("3 and later").
  std::map<std::pair<int, int>, UpdateLinearitySummary> by_camera_pass;
  // Only the first update of each pass at a revisit (pass >= 1), and every other update.
  UpdateLinearitySummary revisit_first;
  UpdateLinearitySummary all;
};

// reports[i] is seed i's report (seeds without one are skipped by the caller).
LinearityStudySummary SummarizeLinearity(const std::vector<EkfLinearityReport>& reports);

// The summary as JSON text (an object), for the study's --out document.
std::string LinearitySummaryJson(const LinearityStudySummary& summary);

// Every update of every seed as CSV: seed, then the EkfUpdateLinearity fields.
std::string LinearityUpdatesCsv(const std::vector<int>& seeds,
                                const std::vector<EkfLinearityReport>& reports);

}  // namespace camnet
