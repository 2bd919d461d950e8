#pragma once
// Sub-pixel re-measurement of a detected tag's black square (DetectorOptions::subpixel_edges).
//
// libapriltag 3.3's refine_edges places each edge at the centroid of a squared 2 px intensity
// difference searched over +-(quad_decimate + 1) px; on a black border narrower than about
// 2.5 px (small or foreshortened tags) the inner half of that response falls on the data
// modules behind the border, and the edge comes out too far outward: tags too large (docs/
// calibration.md, "Rendered images"). This measures each edge instead where the image crosses
// halfway between the tag's black and white: on transversals from the quiet zone's outer edge
// to the border's inner edge (placed with the quad's homography), sampled bilinearly. For a
// straight step edge seen through any symmetric blur and area sampling, that level set is the
// edge itself. A line fitted to the crossings of each edge, intersected with its neighbours',
// gives the corners.

#include <Eigen/Core>
#include <array>
#include <optional>

#include "camnet/detection/gray_image_view.h"

namespace camnet::detection_internal {

// `corners`: the black square's corners in OpenCV pixels (centres on integers), AprilTag order
// (counter-clockwise on screen); `border_modules`: modules across the black square (tag36h11:
// 8). The family must have the classic layout: a one-module black border inside a one-module
// white quiet zone. Returns the re-measured corners, or nothing when an edge cannot be
// measured (too few crossings, lines nearly parallel, or a corner moving more than a module);
// the caller then keeps libapriltag's corners.
std::optional<std::array<Eigen::Vector2d, 4>> RefineTagEdges(
    const GrayImageView& image, const std::array<Eigen::Vector2d, 4>& corners, int border_modules);

}  // namespace camnet::detection_internal
