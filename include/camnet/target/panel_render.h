#pragma once
// Printable panel images at true scale: print at the given dpi with "actual
// size" (no fit-to-page) and the tags have their configured size.

#include "camnet/core/gray_image.h"
#include "camnet/target/target_model.h"

namespace camnet {

struct PanelRenderOptions {
  // A one-line caption (panel name, tag ids, tag size) in the margin below the
  // tags, drawn only where it fits clear of every tag's white border.
  bool caption = true;
  // true: pixels cut by a module edge get the gray of their exact coverage, so
  // edges stay one pixel sharp and sit at their true sub-pixel position.
  // false: pure black/white nearest-neighbour (edges snap to the pixel grid,
  // up to 0.5 px off).
  bool exact_edges = true;
};

// A white page of the panel's size at `dpi` (cols = round(width * dpi / 0.0254),
// likewise rows), each tag drawn from apriltag_to_image and upscaled
// nearest-neighbour so module edges stay crisp. Image column u, row v (OpenCV
// convention, pixel centres on integers) of panel point (x, y):
//   u = (x + width/2) * dpi / 0.0254 - 0.5,  v = (height/2 - y) * dpi / 0.0254 - 0.5.
// Throws std::invalid_argument for a bad panel index or a dpi outside (0, 2400].
GrayImage RenderPanel(const TargetModel& target, int panel_index, double dpi,
                      const PanelRenderOptions& options = {});

}  // namespace camnet
