#include "camnet/sim/render_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace camnet {
namespace {

[[noreturn]] void Reject(const char* field, double value, const std::string& requirement) {
  std::ostringstream msg;
  msg << "RenderOptions: " << field << " = " << value << " must be " << requirement;
  throw std::invalid_argument(msg.str());
}

void CheckRange(const char* field, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    std::ostringstream range;
    range << "in [" << lo << ", " << hi << "]";
    Reject(field, value, range.str());
  }
}

void CheckNonNegative(const char* field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) Reject(field, value, "finite and >= 0");
}

}  // namespace

void RenderOptions::Validate() const {
  if (supersample < 1 || supersample > 8) Reject("supersample", supersample, "in [1, 8]");
  CheckNonNegative("blur_sigma_px", blur_sigma_px);
  CheckNonNegative("noise_sigma", noise_sigma);
  if (!(std::isfinite(exposure_min) && exposure_min > 0.0)) {
    Reject("exposure_min", exposure_min, "finite and > 0");
  }
  if (!(std::isfinite(exposure_max) && exposure_max >= exposure_min)) {
    Reject("exposure_max", exposure_max, "finite and >= exposure_min");
  }
  CheckRange("background_texture", background_texture, 0.0, 1.0);
  CheckNonNegative("plate_margin_m", plate_margin_m);
  CheckRange("panel_shading", panel_shading, 0.0, 1.0);
  CheckRange("white_level", white_level, 0.0, 255.0);
  CheckRange("black_level", black_level, 0.0, 255.0);
  if (!(black_level < white_level)) Reject("black_level", black_level, "below white_level");
  CheckRange("plate_level", plate_level, 0.0, 255.0);
  CheckRange("background_level", background_level, 0.0, 255.0);
  if (!(std::isfinite(near_clip_m) && near_clip_m > 0.0)) {
    Reject("near_clip_m", near_clip_m, "finite and > 0");
  }
  if (max_cached_cameras < 1) Reject("max_cached_cameras", max_cached_cameras, ">= 1");
}

}  // namespace camnet
