#pragma once
// Reading RenderOptions from YAML. A `render:` mapping names any subset of the
// fields of render_options.h (missing ones keep the defaults):
//
//   render:
//     supersample: 3
//     blur_sigma_px: 0.5
//     noise_sigma: 2.0
//     exposure: [0.85, 1.15]      # exposure_min, exposure_max
//     background_texture: 1.0
//     background_seed: 0
//     draw_plate_edges: true
//     plate_margin_m: 0.006
//     panel_shading: 0.3
//     levels: {white: 200, black: 25, plate: 95, background: 120}
//     near_clip_m: 0.05
//     max_cached_cameras: 16

#include "camnet/sim/render_options.h"

namespace camnet {

class ConfigNode;

// Parses the `render:` mapping itself (not the document holding it). Throws ConfigError
// "file:line:col: ..." for an unknown key, a value of the wrong type, or one
// RenderOptions::Validate rejects (reported at the offending key).
RenderOptions ParseRenderOptions(const ConfigNode& render_node);

}  // namespace camnet
