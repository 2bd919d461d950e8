#include "camnet/detection/detector_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "camnet/core/limits.h"
#include "detection/tag_family_table.h"

namespace camnet {
namespace {

[[noreturn]] void Reject(const std::string& field, const std::string& why, double value) {
  std::ostringstream message;
  message << "DetectorOptions::" << field << " = " << value << ": " << why;
  throw std::invalid_argument(message.str());
}

}  // namespace

void DetectorOptions::Validate() const {
  if (detection_internal::FindTagFamilyFunctions(family) == nullptr) {
    throw std::invalid_argument("DetectorOptions::family = '" + family +
                                "': not a libapriltag family (expected one of: " +
                                detection_internal::TagFamilyNames() + ")");
  }
  // NaN fails every comparison, so each check is written to reject it too.
  if (!(std::isfinite(quad_decimate) && quad_decimate >= 1.0)) {
    Reject("quad_decimate", "must be a finite number >= 1", quad_decimate);
  }
  if (!(std::isfinite(quad_sigma) && quad_sigma >= 0.0)) {
    Reject("quad_sigma", "must be a finite number >= 0 (pixels)", quad_sigma);
  }
  if (!(std::isfinite(decode_sharpening) && decode_sharpening >= 0.0)) {
    Reject("decode_sharpening", "must be a finite number >= 0", decode_sharpening);
  }
  if (nthreads < 1 || nthreads > limits::kMaxThreads) {
    Reject("nthreads", "must be in [1, " + std::to_string(limits::kMaxThreads) + "] (threads)",
           nthreads);
  }
  if (max_hamming < 0 || max_hamming > 2) {
    Reject("max_hamming", "must be 0, 1 or 2 (3 needs a prohibitively large decode table)",
           max_hamming);
  }
  if (!(std::isfinite(min_decision_margin) && min_decision_margin >= 0.0)) {
    Reject("min_decision_margin", "must be a finite number >= 0 (grey levels)",
           min_decision_margin);
  }
}

std::string SupportedDetectorFamilies() { return detection_internal::TagFamilyNames(); }

}  // namespace camnet
