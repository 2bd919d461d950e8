#include "detection/edge_refinement.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace camnet::detection_internal {
namespace {

// The tag's black level: this quantile of the grey at the centres of the black square's
// modules (most of them black, the darkest inside black clusters where no blur reaches).
constexpr double kBlackQuantile = 0.1;
// Samples along each edge (per pixel of its length) and along each transversal (per pixel).
constexpr double kEdgeSamplesPerPx = 2.0;
constexpr double kProfileSamplesPerPx = 10.0;
// At most this many transversals per edge, and each at most this far (px) to either side of
// libapriltag's edge (which is within about a pixel): large tags cost no more than needed.
constexpr int kMaxTransversals = 200;
constexpr double kMaxSearchPx = 3.0;
// Fewer crossings than this on an edge: the edge is not measured.
constexpr int kMinCrossings = 4;

// The homography taking the square's corners q[k] to p[k] (8 x 8 direct solve, h33 = 1).
Eigen::Matrix3d HomographyFromCorners(const std::array<Eigen::Vector2d, 4>& q,
                                      const std::array<Eigen::Vector2d, 4>& p) {
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double x = q[k].x(), y = q[k].y(), u = p[k].x(), v = p[k].y();
    A.row(2 * k) << x, y, 1.0, 0.0, 0.0, 0.0, -u * x, -u * y;
    A.row(2 * k + 1) << 0.0, 0.0, 0.0, x, y, 1.0, -v * x, -v * y;
    b(2 * k) = u;
    b(2 * k + 1) = v;
  }
  const Eigen::Matrix<double, 8, 1> h = A.partialPivLu().solve(b);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return H;
}

// Bilinear grey level at (x, y) in OpenCV pixels; NaN outside the image (or for a non-finite
// position: the comparisons below fail before any conversion to int).
double Sample(const GrayImageView& image, double x, double y) {
  if (!(x >= 0.0 && y >= 0.0 && x < image.width - 1 && y < image.height - 1)) return NAN;
  const double fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const double ax = x - fx, ay = y - fy;
  const std::uint8_t* row0 = image.data + static_cast<std::ptrdiff_t>(y0) * image.stride + x0;
  const std::uint8_t* row1 = row0 + image.stride;
  return (1.0 - ay) * ((1.0 - ax) * row0[0] + ax * row0[1]) +
         ay * ((1.0 - ax) * row1[0] + ax * row1[1]);
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(q * (values.size() - 1) + 0.5);
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

// One transversal of an edge: from the quiet zone to the black border, at most a module (and
// kMaxSearchPx) to either side of the edge.
struct Transversal {
  Eigen::Vector2d outer, edge, inner;  // OpenCV pixels
};

struct EdgeData {
  std::vector<Transversal> transversals;
  double white = NAN;      // median grey at the quiet zone's middle
  double border_px = 0.0;  // mean width of the black border, px
};

// Where the profile along `t` falls through `mid` (white outside to black inside), closest
// to the transversal's edge point; nothing if it never does or the profile leaves the image.
// The profile is sampled at n + 1 points and the crossing interpolated between neighbours.
// Samples are taken from the edge point outward, in both directions, and the search stops
// once no unexamined pair of samples can hold a closer crossing: libapriltag's edge is within
// about a pixel, so most of the profile (which reaches up to 3 px to either side) is never
// sampled. The answer is the one a scan of every sample would give.
std::optional<Eigen::Vector2d> Crossing(const GrayImageView& image, const Transversal& t,
                                        double mid) {
  const Eigen::Vector2d span = t.inner - t.outer;
  const double length = span.norm();
  const int n = std::max(4, static_cast<int>(std::ceil(length * kProfileSamplesPerPx)));
  const auto point_at = [&](int i) {
    return (t.outer + span * (static_cast<double>(i) / n)).eval();
  };
  // The sampled region is convex: the whole profile is inside iff both of its ends are.
  const Eigen::Vector2d first = point_at(0), last = point_at(n);
  if (std::isnan(Sample(image, first.x(), first.y())) ||
      std::isnan(Sample(image, last.x(), last.y()))) {
    return std::nullopt;
  }
  std::vector<double> values(static_cast<std::size_t>(n) + 1, NAN);
  const auto value_at = [&](int i) {
    double& v = values[static_cast<std::size_t>(i)];
    if (std::isnan(v)) {
      const Eigen::Vector2d p = point_at(i);
      v = Sample(image, p.x(), p.y());
    }
    return v;
  };
  // The edge point's position along the profile, in samples (it lies on the profile's line:
  // a homography maps the transversal's line to a line).
  const double e = std::clamp(span.dot(t.edge - t.outer) / (length * length), 0.0, 1.0) * n;
  const double px_per_sample = length / n;
  // Pairs (i - 1, i), i = 1..n; the pair starting below e and the one above it come first.
  int down = std::clamp(static_cast<int>(std::floor(e)), 0, n - 1) + 1;  // next pair downward
  int up = down + 1;                                                     // next pair upward
  std::optional<Eigen::Vector2d> best;
  double best_distance = HUGE_VAL;
  int best_pair = 0;
  const auto examine = [&](int i) {
    const double previous = value_at(i - 1), value = value_at(i);
    if (!(previous > mid && value <= mid)) return;
    const double a = (previous - mid) / (previous - value);
    const Eigen::Vector2d previous_point = point_at(i - 1);
    const Eigen::Vector2d crossing = previous_point + a * (point_at(i) - previous_point);
    const double distance = (crossing - t.edge).norm();
    // A scan from the outer end keeps the first of equally close crossings.
    if (distance < best_distance || (distance == best_distance && i < best_pair)) {
      best_distance = distance;
      best = crossing;
      best_pair = i;
    }
  };
  // How far (px) the closest point of pair i can be from the edge point, along the profile;
  // the edge point may sit off the profile's line by rounding only.
  const auto reach = [&](int i) {
    const double lo = i - 1, hi = i;
    const double along = e < lo ? lo - e : (e > hi ? e - hi : 0.0);
    return along * px_per_sample;
  };
  while (down >= 1 || up <= n) {
    const double d_down = down >= 1 ? reach(down) : HUGE_VAL;
    const double d_up = up <= n ? reach(up) : HUGE_VAL;
    // 1e-9 px of slack for the rounding of the projection above.
    if (std::min(d_down, d_up) > best_distance + 1e-9) break;
    if (d_down <= d_up) {
      examine(down--);
    } else {
      examine(up++);
    }
  }
  return best;
}

// Total least squares line through `points`: a point on it and its unit direction.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> FitLine(
    const std::vector<Eigen::Vector2d>& points) {
  if (static_cast<int>(points.size()) < kMinCrossings) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  return std::make_pair(mean, Eigen::Vector2d(eig.eigenvectors().col(1)));
}

}  // namespace

std::optional<std::array<Eigen::Vector2d, 4>> RefineTagEdges(
    const GrayImageView& image, const std::array<Eigen::Vector2d, 4>& corners, int border_modules) {
  // The black square as [-1, 1]^2, its corners in the detection's cyclic order; one module is
  // 2 / border_modules of it.
  const std::array<Eigen::Vector2d, 4> square = {
      Eigen::Vector2d(-1.0, -1.0), Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(1.0, 1.0),
      Eigen::Vector2d(-1.0, 1.0)};
  const Eigen::Matrix3d H = HomographyFromCorners(square, corners);
  if (!H.allFinite()) return std::nullopt;
  const auto to_image = [&H](const Eigen::Vector2d& q) {
    return (H * q.homogeneous()).hnormalized().eval();
  };
  const double module = 2.0 / border_modules;

  std::array<EdgeData, 4> edges;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d outward = 0.5 * (square[k] + square[(k + 1) % 4]);  // unit axis
    const Eigen::Vector2d along = 0.5 * (square[(k + 1) % 4] - square[k]);    // unit axis
    const double length_px = (corners[(k + 1) % 4] - corners[k]).norm();
    // Along the edge, one module short of each corner: there the other edge's blur begins.
    const int n = std::clamp(static_cast<int>(std::ceil(length_px * kEdgeSamplesPerPx)),
                             kMinCrossings, kMaxTransversals);
    std::vector<double> whites;
    EdgeData& edge = edges[k];
    for (int i = 0; i < n; ++i) {
      const double a = (1.0 - module) * (2.0 * (i + 0.5) / n - 1.0);
      const auto at = [&](double d) { return to_image(d * outward + a * along); };
      const Eigen::Vector2d on_edge = at(1.0);
      const double module_px = (on_edge - at(1.0 - module)).norm();
      const double reach = module * std::min(1.0, kMaxSearchPx / module_px);
      const Transversal t{at(1.0 + reach), on_edge, at(1.0 - reach)};
      // The quiet zone's middle: the surroundings beyond it may be any grey.
      const Eigen::Vector2d white_middle = at(1.0 + 0.5 * module);
      const double white = Sample(image, white_middle.x(), white_middle.y());
      if (std::isnan(white)) continue;
      whites.push_back(white);
      edge.border_px += module_px;
      edge.transversals.push_back(t);
    }
    if (static_cast<int>(edge.transversals.size()) < kMinCrossings) return std::nullopt;
    edge.border_px /= static_cast<double>(edge.transversals.size());
    edge.white = Quantile(whites, 0.5);
  }
  // One black level for the tag: the middle of a one-module border is greyed by the blur of
  // both its edges (by 10 % of the contrast on 2 px modules under a 0.5 px blur), which would
  // move the halfway level and with it every edge outward.
  std::vector<double> module_greys;
  for (int i = 0; i < border_modules; ++i) {
    for (int j = 0; j < border_modules; ++j) {
      const Eigen::Vector2d p =
          to_image(Eigen::Vector2d(-1.0 + (i + 0.5) * module, -1.0 + (j + 0.5) * module));
      const double grey = Sample(image, p.x(), p.y());
      if (!std::isnan(grey)) module_greys.push_back(grey);
    }
  }
  const double black = Quantile(module_greys, kBlackQuantile);

  std::array<std::pair<Eigen::Vector2d, Eigen::Vector2d>, 4> lines;
  for (int k = 0; k < 4; ++k) {
    const EdgeData& edge = edges[k];
    if (!(edge.white > black)) return std::nullopt;
    const double mid = 0.5 * (edge.white + black);
    std::vector<Eigen::Vector2d> crossings;
    for (const Transversal& t : edge.transversals) {
      if (const auto c = Crossing(image, t, mid)) crossings.push_back(*c);
    }
    const auto line = FitLine(crossings);
    if (!line) return std::nullopt;
    lines[k] = *line;
  }

  // Corner k joins edge k - 1 (corner k-1 to k) and edge k (corner k to k+1).
  std::array<Eigen::Vector2d, 4> refined;
  for (int k = 0; k < 4; ++k) {
    const auto& [p, u] = lines[(k + 3) % 4];
    const auto& [q, w] = lines[k];
    Eigen::Matrix2d A;
    A << u, -w;
    if (std::abs(A.determinant()) < 1e-3) return std::nullopt;
    const Eigen::Vector2d st = A.partialPivLu().solve(q - p);
    refined[k] = p + st(0) * u;
    const double module_px = edges[k].border_px;
    if (!((refined[k] - corners[k]).norm() <= std::max(1.0, module_px))) return std::nullopt;
  }
  return refined;
}

}  // namespace camnet::detection_internal
