#include "camnet/estimation/ekf/ekf_options.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace camnet {

void EkfOptions::Validate() const {
  // NaN fails every comparison below, so it is rejected with the field's message.
  if (!(gate_chi2 > 0.0)) {
    throw std::invalid_argument("EkfOptions.gate_chi2 must be > 0 (got " +
                                std::to_string(gate_chi2) + "); use infinity to disable gating");
  }
  if (!(min_cos_pitch >= 1e-9 && min_cos_pitch < 1.0)) {
    throw std::invalid_argument("EkfOptions.min_cos_pitch must be in [1e-9, 1) (got " +
                                std::to_string(min_cos_pitch) + ")");
  }
  if (!(symmetry_tolerance >= 0.0 && symmetry_tolerance < 1.0)) {
    throw std::invalid_argument("EkfOptions.symmetry_tolerance must be in [0, 1) (got " +
                                std::to_string(symmetry_tolerance) + ")");
  }
}

}  // namespace camnet
