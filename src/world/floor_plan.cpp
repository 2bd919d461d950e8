#include "camnet/world/floor_plan.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "camnet/config/config_node.h"

namespace camnet {

FloorPlan::FloorPlan(int width, int height, std::vector<std::uint8_t> occupied,
                     const Eigen::Vector2d& metres_per_pixel, const Eigen::Vector2d& origin)
    : width_(width),
      height_(height),
      occupied_(std::move(occupied)),
      mpp_(metres_per_pixel),
      origin_(origin) {
  if (width_ <= 0 || height_ <= 0 ||
      occupied_.size() != static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)) {
    throw std::invalid_argument("FloorPlan: " + std::to_string(occupied_.size()) +
                                " cells do not make a " + std::to_string(width_) + " x " +
                                std::to_string(height_) + " grid");
  }
  if (!(mpp_.x() > 0.0) || !(mpp_.y() > 0.0) || !mpp_.allFinite()) {
    throw std::invalid_argument("FloorPlan: metres per pixel must be > 0 on both axes");
  }
  if (!origin_.allFinite()) throw std::invalid_argument("FloorPlan: origin must be finite");
}

FloorPlan FloorPlan::Load(const std::filesystem::path& image,
                          const Eigen::Vector2d& metres_per_pixel, const Eigen::Vector2d& origin,
                          int threshold) {
  const cv::Mat gray = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
  if (gray.empty()) throw ConfigError(image.string() + ": cannot read the floor-plan image");
  if (threshold < 0 || threshold > 255) {
    throw std::invalid_argument("FloorPlan::Load: threshold must be 0..255");
  }
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(gray.rows) * gray.cols);
  for (int r = 0; r < gray.rows; ++r) {
    for (int c = 0; c < gray.cols; ++c) {
      occupied[static_cast<std::size_t>(r) * gray.cols + c] =
          gray.at<std::uint8_t>(r, c) < threshold;
    }
  }
  return FloorPlan(gray.cols, gray.rows, std::move(occupied), metres_per_pixel, origin);
}

Eigen::Vector2d FloorPlan::size_m() const {
  return Eigen::Vector2d(width_ * mpp_.x(), height_ * mpp_.y());
}

bool FloorPlan::Occupied(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return true;
  return occupied_[static_cast<std::size_t>(row) * width_ + col] != 0;
}

namespace {

// floor(cells) as an int for a plan `size` cells wide. A coordinate more than a cell outside
// (or NaN) becomes -1 or size + 1: still outside, with no conversion of a value out of int's
// range (undefined behaviour, e.g. for a point 1e67 m away).
int FloorCell(double cells, int size) {
  if (!(cells >= -1.0)) return -1;
  if (cells >= size + 1.0) return size + 1;
  return static_cast<int>(std::floor(cells));
}

}  // namespace

void FloorPlan::CellOf(const Eigen::Vector2d& p, int* col, int* row) const {
  *col = FloorCell((p.x() - origin_.x()) / mpp_.x(), width_);
  *row = height_ - 1 - FloorCell((p.y() - origin_.y()) / mpp_.y(), height_);
}

Eigen::Vector2d FloorPlan::CellCenter(int col, int row) const {
  return Eigen::Vector2d(origin_.x() + (col + 0.5) * mpp_.x(),
                         origin_.y() + (height_ - 1 - row + 0.5) * mpp_.y());
}

bool FloorPlan::IsFree(const Eigen::Vector2d& p) const {
  int col = 0, row = 0;
  CellOf(p, &col, &row);
  return !Occupied(col, row);
}

bool FloorPlan::Blocks(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world) const {
  return SegmentBlocked(a_world.head<2>(), b_world.head<2>());
}

bool FloorPlan::SegmentBlocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  // Grid traversal (Amanatides & Woo) in cell units with u = column and w =
  // cells up from the bottom edge; on an exact corner crossing both side
  // cells are tested, so a diagonal slit between two wall cells blocks.
  const double u0 = (a.x() - origin_.x()) / mpp_.x();
  const double w0 = (a.y() - origin_.y()) / mpp_.y();
  const double u1 = (b.x() - origin_.x()) / mpp_.x();
  const double w1 = (b.y() - origin_.y()) / mpp_.y();
  // Outside the image is occupied, and the traversal tests both end cells: an end outside (or
  // not finite) blocks. The casts below then stay in range.
  const auto inside = [](double c, int size) { return c >= 0.0 && c < size; };
  if (!inside(u0, width_) || !inside(w0, height_) || !inside(u1, width_) || !inside(w1, height_)) {
    return true;
  }
  int cu = static_cast<int>(std::floor(u0));
  int cw = static_cast<int>(std::floor(w0));
  const int eu = static_cast<int>(std::floor(u1));
  const int ew = static_cast<int>(std::floor(w1));
  auto wall = [&](int u, int w) { return Occupied(u, height_ - 1 - w); };
  const double du = u1 - u0;
  const double dw = w1 - w0;
  const int su = du > 0 ? 1 : (du < 0 ? -1 : 0);
  const int sw = dw > 0 ? 1 : (dw < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  double t_max_u = su == 0 ? inf : ((su > 0 ? cu + 1 - u0 : u0 - cu) / std::abs(du));
  double t_max_w = sw == 0 ? inf : ((sw > 0 ? cw + 1 - w0 : w0 - cw) / std::abs(dw));
  const double t_delta_u = su == 0 ? inf : 1.0 / std::abs(du);
  const double t_delta_w = sw == 0 ? inf : 1.0 / std::abs(dw);
  if (wall(cu, cw)) return true;
  const int max_steps = std::abs(eu - cu) + std::abs(ew - cw) + 2;
  for (int i = 0; i < max_steps && (cu != eu || cw != ew); ++i) {
    if (std::abs(t_max_u - t_max_w) < 1e-12) {
      if (wall(cu + su, cw) || wall(cu, cw + sw)) return true;
      cu += su;
      cw += sw;
      t_max_u += t_delta_u;
      t_max_w += t_delta_w;
    } else if (t_max_u < t_max_w) {
      cu += su;
      t_max_u += t_delta_u;
    } else {
      cw += sw;
      t_max_w += t_delta_w;
    }
    if (wall(cu, cw)) return true;
  }
  return false;
}

FloorPlan FloorPlan::Inflated(double radius_m) const {
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("FloorPlan::Inflated: radius must be >= 0");
  }
  const int rx = static_cast<int>(std::ceil(radius_m / mpp_.x()));
  const int ry = static_cast<int>(std::ceil(radius_m / mpp_.y()));
  cv::Mat grid(height_, width_, CV_8U);
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) grid.at<std::uint8_t>(r, c) = Occupied(c, r) ? 255 : 0;
  }
  // The element holds every offset whose cell centre lies within radius_m,
  // measured in metres with each axis' own scale.
  cv::Mat element(2 * ry + 1, 2 * rx + 1, CV_8U);
  for (int dy = -ry; dy <= ry; ++dy) {
    for (int dx = -rx; dx <= rx; ++dx) {
      const double d = std::hypot(dx * mpp_.x(), dy * mpp_.y());
      element.at<std::uint8_t>(dy + ry, dx + rx) = d <= radius_m ? 1 : 0;
    }
  }
  cv::Mat grown;
  // Outside the image is wall too, so the border grows inward.
  cv::dilate(grid, grown, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(255));
  std::vector<std::uint8_t> occupied(occupied_.size());
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      occupied[static_cast<std::size_t>(r) * width_ + c] = grown.at<std::uint8_t>(r, c) != 0;
    }
  }
  return FloorPlan(width_, height_, std::move(occupied), mpp_, origin_);
}

FloorPlan FloorPlan::Coarsened(int factor) const {
  if (factor < 1) throw std::invalid_argument("FloorPlan::Coarsened: factor must be >= 1");
  if (factor == 1) return *this;
  const int w = (width_ + factor - 1) / factor;
  const int h = (height_ + factor - 1) / factor;
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(w) * h, 0);
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      if (Occupied(c, r)) occupied[static_cast<std::size_t>(r / factor) * w + c / factor] = 1;
    }
  }
  // The merged image keeps its top-left corner; the world origin is its bottom-left one.
  const Eigen::Vector2d mpp = mpp_ * factor;
  const Eigen::Vector2d origin(origin_.x(), origin_.y() + height_ * mpp_.y() - h * mpp.y());
  return FloorPlan(w, h, std::move(occupied), mpp, origin);
}

std::vector<std::uint8_t> FloorPlan::ReachableFrom(const Eigen::Vector2d& p) const {
  std::vector<std::uint8_t> reach(static_cast<std::size_t>(width_) * height_, 0);
  int c0 = 0, r0 = 0;
  CellOf(p, &c0, &r0);
  if (Occupied(c0, r0)) return reach;
  std::vector<std::pair<int, int>> stack = {{c0, r0}};
  reach[static_cast<std::size_t>(r0) * width_ + c0] = 1;
  while (!stack.empty()) {
    const auto [c, r] = stack.back();
    stack.pop_back();
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int nc = c + dc, nr = r + dr;
        if (Occupied(nc, nr)) continue;
        std::uint8_t& seen = reach[static_cast<std::size_t>(nr) * width_ + nc];
        if (seen) continue;
        seen = 1;
        stack.push_back({nc, nr});
      }
    }
  }
  return reach;
}

double FloorPlan::Clearance(const Eigen::Vector2d& p, double max_m) const {
  int col = 0, row = 0;
  CellOf(p, &col, &row);
  const Eigen::Vector2d centre = CellCenter(col, row);
  // Past the image every cell is a wall, so no search needs to reach farther than its size.
  const int rx = static_cast<int>(std::min(std::ceil(max_m / mpp_.x()), width_ + 1.0));
  const int ry = static_cast<int>(std::min(std::ceil(max_m / mpp_.y()), height_ + 1.0));
  double best = max_m;
  for (int dy = -ry; dy <= ry; ++dy) {
    for (int dx = -rx; dx <= rx; ++dx) {
      if (!Occupied(col + dx, row + dy)) continue;
      best = std::min(best, (CellCenter(col + dx, row + dy) - centre).norm());
    }
  }
  return best;
}

}  // namespace camnet
