#include "camnet/sim/render_config.h"

#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "camnet/config/config_node.h"

namespace camnet {
namespace {

// Validates right after each field is read. The defaults are valid and every earlier field
// has passed, so a failure is this field's and the error points at its value.
void ValidateAt(const ConfigNode& node, const RenderOptions& options) {
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
}

template <typename T>
void ReadField(const ConfigNode& node, const char* key, T RenderOptions::*field,
               RenderOptions& options) {
  const auto child = node.Optional(key);
  if (!child) return;
  options.*field = child->As<T>();
  ValidateAt(*child, options);
}

}  // namespace

RenderOptions ParseRenderOptions(const ConfigNode& node) {
  node.ExpectMap();
  node.ExpectKeys({"supersample", "blur_sigma_px", "noise_sigma", "exposure", "background_texture",
                   "background_seed", "draw_plate_edges", "plate_margin_m", "panel_shading",
                   "levels", "near_clip_m", "max_cached_cameras"});
  RenderOptions options;
  ReadField(node, "supersample", &RenderOptions::supersample, options);
  ReadField(node, "blur_sigma_px", &RenderOptions::blur_sigma_px, options);
  ReadField(node, "noise_sigma", &RenderOptions::noise_sigma, options);
  if (const auto exposure = node.Optional("exposure")) {
    const std::vector<double> range = node.GetNumbers("exposure", 2);
    options.exposure_min = range[0];
    options.exposure_max = range[1];
    ValidateAt(*exposure, options);
  }
  ReadField(node, "background_texture", &RenderOptions::background_texture, options);
  if (const auto seed = node.Optional("background_seed")) {
    const auto value = seed->As<std::int64_t>();
    seed->Check(value >= 0, "background_seed must be >= 0");
    options.background_seed = static_cast<std::uint64_t>(value);
  }
  ReadField(node, "draw_plate_edges", &RenderOptions::draw_plate_edges, options);
  ReadField(node, "plate_margin_m", &RenderOptions::plate_margin_m, options);
  ReadField(node, "panel_shading", &RenderOptions::panel_shading, options);
  if (const auto levels = node.Optional("levels")) {
    levels->ExpectMap();
    levels->ExpectKeys({"white", "black", "plate", "background"});
    const std::pair<const char*, double RenderOptions::*> fields[] = {
        {"white", &RenderOptions::white_level},
        {"black", &RenderOptions::black_level},
        {"plate", &RenderOptions::plate_level},
        {"background", &RenderOptions::background_level}};
    // Read together and checked together: white and black are only valid as a pair.
    for (const auto& [key, field] : fields) {
      options.*field = levels->Get<double>(key, options.*field);
    }
    ValidateAt(*levels, options);
  }
  ReadField(node, "near_clip_m", &RenderOptions::near_clip_m, options);
  ReadField(node, "max_cached_cameras", &RenderOptions::max_cached_cameras, options);
  return options;
}

}  // namespace camnet
