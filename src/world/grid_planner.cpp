#include "camnet/world/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace camnet {

double PolylineLength(const std::vector<Eigen::Vector2d>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

std::optional<std::vector<Eigen::Vector2d>> PlanGridPath(const FloorPlan& plan,
                                                         const Eigen::Vector2d& start,
                                                         const Eigen::Vector2d& goal) {
  int sc = 0, sr = 0, gc = 0, gr = 0;
  plan.CellOf(start, &sc, &sr);
  plan.CellOf(goal, &gc, &gr);
  if (plan.Occupied(sc, sr)) throw std::invalid_argument("PlanGridPath: start is in a wall");
  if (plan.Occupied(gc, gr)) throw std::invalid_argument("PlanGridPath: goal is in a wall");

  const int w = plan.width();
  const int h = plan.height();
  const double mx = plan.metres_per_pixel().x();
  const double my = plan.metres_per_pixel().y();
  auto index = [w](int c, int r) { return static_cast<std::size_t>(r) * w + c; };
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  // Euclidean distance in metres: admissible for 8-connected moves.
  auto heuristic = [&](int c, int r) { return std::hypot((c - gc) * mx, (r - gr) * my); };
  using Entry = std::pair<double, std::int32_t>;  // (f, cell); ties broken by cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[index(sc, sr)] = 0.0;
  open.push({heuristic(sc, sr), static_cast<std::int32_t>(index(sc, sr))});
  const int dc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int dr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const auto [f, cell] = open.top();
    open.pop();
    if (closed[cell]) continue;
    closed[cell] = 1;
    const int c = cell % w;
    const int r = cell / w;
    if (c == gc && r == gr) {
      found = true;
      break;
    }
    for (int k = 0; k < 8; ++k) {
      const int nc = c + dc[k];
      const int nr = r + dr[k];
      if (plan.Occupied(nc, nr)) continue;
      // No corner cutting: a diagonal move needs both side cells free.
      if (k >= 4 && (plan.Occupied(c + dc[k], r) || plan.Occupied(c, r + dr[k]))) continue;
      const std::size_t ni = index(nc, nr);
      const double g = cost[cell] + std::hypot(dc[k] * mx, dr[k] * my);
      if (g < cost[ni]) {
        cost[ni] = g;
        parent[ni] = cell;
        open.push({g + heuristic(nc, nr), static_cast<std::int32_t>(ni)});
      }
    }
  }
  if (!found) return std::nullopt;

  std::vector<Eigen::Vector2d> cells;
  for (std::int32_t cell = static_cast<std::int32_t>(index(gc, gr)); cell >= 0;
       cell = parent[cell]) {
    cells.push_back(plan.CellCenter(cell % w, cell / w));
  }
  std::reverse(cells.begin(), cells.end());
  cells.front() = start;
  cells.back() = goal;

  // Greedy shortcuts: from each kept point, go as far along the cell path as
  // a straight free leg reaches.
  std::vector<Eigen::Vector2d> path = {start};
  std::size_t i = 0;
  while (i + 1 < cells.size()) {
    std::size_t j = i + 1;
    while (j + 1 < cells.size() && !plan.SegmentBlocked(cells[i], cells[j + 1])) ++j;
    path.push_back(cells[j]);
    i = j;
  }
  return path;
}

}  // namespace camnet
