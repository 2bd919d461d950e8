#pragma once
// A floor plan from an occupancy bitmap (dark = wall), with a size per pixel
// given per axis (Stage's bitmaps are stretched independently in x and y).
// Walls are taken to be taller than any camera, so a wall cell anywhere under
// a line of sight blocks it.
//
// World frame of the plan: x to the right along image columns, y up (image
// row 0 is the top, +y edge); `origin` is the world position of the image's
// bottom-left corner. Cell (col, row) covers
//   x in origin.x + [col, col + 1) * mpp.x,
//   y in origin.y + [height - 1 - row, height - row) * mpp.y.
// Everything outside the image counts as occupied.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "camnet/world/occluder.h"

namespace camnet {

class FloorPlan : public Occluder {
 public:
  // `occupied` is row-major, width * height, non-zero = wall. Throws
  // std::invalid_argument for sizes that do not match or a non-positive mpp.
  FloorPlan(int width, int height, std::vector<std::uint8_t> occupied,
            const Eigen::Vector2d& metres_per_pixel,
            const Eigen::Vector2d& origin = Eigen::Vector2d::Zero());

  // Reads a PNG (any bit depth, colour converted to grey); pixels darker than
  // `threshold` (0..255) are walls. Throws ConfigError "file: ..." if the file
  // cannot be read.
  static FloorPlan Load(const std::filesystem::path& image, const Eigen::Vector2d& metres_per_pixel,
                        const Eigen::Vector2d& origin = Eigen::Vector2d::Zero(),
                        int threshold = 128);

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Vector2d& metres_per_pixel() const { return mpp_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  Eigen::Vector2d size_m() const;

  bool Occupied(int col, int row) const;  // outside the image: true
  // The cell holding a world point (may be outside the image).
  void CellOf(const Eigen::Vector2d& p, int* col, int* row) const;
  Eigen::Vector2d CellCenter(int col, int row) const;
  bool IsFree(const Eigen::Vector2d& p) const;

  // True when the floor projection of a -> b crosses a wall cell (every cell
  // the segment passes through is tested, corners included).
  bool Blocks(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world) const override;
  bool SegmentBlocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  // A plan whose walls are grown by `radius_m` (an ellipse in pixels when the
  // axes differ): the free cells are where a robot of that radius fits.
  FloorPlan Inflated(double radius_m) const;

  // A plan with factor x factor cells merged into one, a wall when any of them is: thin walls
  // stay closed, the grid shrinks factor^2 times (path planning over a large building map).
  // Throws std::invalid_argument for factor < 1.
  FloorPlan Coarsened(int factor) const;
  // The free cells reachable from `p` by 8-connected moves (row-major, width * height; 1 =
  // reachable). All zero when p is in a wall.
  std::vector<std::uint8_t> ReachableFrom(const Eigen::Vector2d& p) const;
  // Distance in metres from the cell centre to the nearest wall cell centre,
  // capped at `max_m` (for placing nodes with clearance).
  double Clearance(const Eigen::Vector2d& p, double max_m) const;

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> occupied_;
  Eigen::Vector2d mpp_;
  Eigen::Vector2d origin_;
};

}  // namespace camnet
