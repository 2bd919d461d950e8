// Generated worlds of a scenario: random camera graphs and floor plans with
// cameras at nodes, and the lap that visits the nodes.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "camnet/core/limits.h"
#include "camnet/world/camera_placement.h"
#include "camnet/world/grid_planner.h"
#include "sim/scenario_parts.h"

namespace camnet::scenario_parts {
namespace {

// The largest clearance or offset a node search takes (a wall search's radius, steps across a
// corridor): a building's corridors are metres wide. The messages below say 10.
constexpr double kMaxClearanceM = 10.0;
// Points tried on either side of a corridor node (at least every half cell, fewer on a fine
// plan with a wide offset): the search's cost stays bounded by numbers from the file.
constexpr int kMaxOffsetSteps = 100;

Eigen::Vector2d Pair(const ConfigNode& node) {
  node.Check(node.IsSequence() && node.size() == 2, "expected two numbers");
  return Eigen::Vector2d(node.at(0).As<double>(), node.at(1).As<double>());
}

CameraPlacement ParsePlacement(const ConfigNode& root, const CameraModel& lens,
                               double look_at_height) {
  CameraPlacement p;
  p.lens = lens;
  p.look_at_height_m = look_at_height;
  if (const auto node = root.Optional("camera_placement")) {
    node->ExpectMap();
    node->ExpectKeys({"height", "standoff", "focal_jitter", "principal_jitter_px", "k1",
                      "k2_max_abs", "tangential_max_abs"});
    if (node->Has("height")) {
      const Eigen::Vector2d h = Pair((*node)["height"]);
      p.height_min_m = h.x();
      p.height_max_m = h.y();
    }
    if (node->Has("standoff")) {
      const Eigen::Vector2d d = Pair((*node)["standoff"]);
      p.standoff_min_m = d.x();
      p.standoff_max_m = d.y();
    }
    if (node->Has("k1")) {
      const Eigen::Vector2d k = Pair((*node)["k1"]);
      p.k1_min = k.x();
      p.k1_max = k.y();
    }
    p.focal_jitter = node->Get<double>("focal_jitter", p.focal_jitter);
    p.principal_jitter_px = node->Get<double>("principal_jitter_px", p.principal_jitter_px);
    p.k2_max_abs = node->Get<double>("k2_max_abs", p.k2_max_abs);
    p.tangential_max_abs = node->Get<double>("tangential_max_abs", p.tangential_max_abs);
    ValidateAt(*node, [&] { p.Validate(); });
  }
  return p;
}

CameraGraph MakeGraph(const ConfigNode& world, const std::vector<Eigen::Vector2d>& nodes) {
  const std::string name = world.Get<std::string>("graph", "delaunay");
  if (name == "delaunay") return DelaunayGraph(nodes);
  if (name == "complete") return CompleteGraph(nodes);
  world["graph"].Fail("unknown graph '" + name + "' (expected delaunay or complete)");
}

// Nodes in free space of the inflated plan, with clearance, spacing, and reachable from the
// `region` point (default: the first node), so they all lie in one connected part of the
// building (a plan's outside is free space too).
std::vector<Eigen::Vector2d> RandomFreeNodes(const ConfigNode& node, const FloorPlan& inflated) {
  node.ExpectMap();
  node.ExpectKeys({"count", "min_spacing", "min_clearance", "seed", "region"});
  const int count = node.Get<int>("count");
  node["count"].Check(count >= 2 && count <= limits::kMaxCameras,
                      "count must be in [2, " + std::to_string(limits::kMaxCameras) + "]");
  const double spacing = node.Get<double>("min_spacing", 2.0);
  node.Check(std::isfinite(spacing) && spacing >= 0.0, "min_spacing must be >= 0");
  const double clearance = node.Get<double>("min_clearance", 0.5);
  node.Check(clearance >= 0.0 && clearance <= kMaxClearanceM, "min_clearance must be in [0, 10] m");
  std::mt19937_64 rng(static_cast<std::uint64_t>(node.Get<std::int64_t>("seed", 0)));
  const Eigen::Vector2d size = inflated.size_m();
  std::uniform_real_distribution<double> ux(0.0, size.x());
  std::uniform_real_distribution<double> uy(0.0, size.y());
  std::vector<std::uint8_t> reachable;
  if (node.Has("region")) {
    const Eigen::Vector2d region = Pair(node["region"]);
    node["region"].Check(inflated.IsFree(region), "region point is not in free space");
    reachable = inflated.ReachableFrom(region);
  }
  std::vector<Eigen::Vector2d> nodes;
  for (int attempt = 0; attempt < 2000 * count && static_cast<int>(nodes.size()) < count;
       ++attempt) {
    const Eigen::Vector2d p = inflated.origin() + Eigen::Vector2d(ux(rng), uy(rng));
    if (!inflated.IsFree(p) || inflated.Clearance(p, clearance) < clearance) continue;
    if (std::any_of(nodes.begin(), nodes.end(),
                    [&](const Eigen::Vector2d& q) { return (p - q).norm() < spacing; })) {
      continue;
    }
    if (reachable.empty()) reachable = inflated.ReachableFrom(p);  // the first node's part
    int col = 0, row = 0;
    inflated.CellOf(p, &col, &row);
    if (!reachable[static_cast<std::size_t>(row) * inflated.width() + col]) continue;
    nodes.push_back(p);
  }
  node.Check(static_cast<int>(nodes.size()) == count,
             "could place only " + std::to_string(nodes.size()) + " of " + std::to_string(count) +
                 " nodes in reachable free space");
  return nodes;
}

// `count` nodes evenly spaced by arc length along the robot's shortest path from `from` to `to`
// (A* on the inflated plan: a corridor's course, round what stands in it), each moved across
// the path, at most `max_offset` either way, to the point farthest from any wall (the
// corridor's middle), which must have `min_clearance`: cameras along a corridor, a chain. A
// node with no such point, or ends with no path between them, is an error.
std::vector<Eigen::Vector2d> CorridorNodes(const ConfigNode& node, const FloorPlan& inflated) {
  node.ExpectMap();
  node.ExpectKeys({"count", "from", "to", "min_clearance", "max_offset"});
  const int count = node.Get<int>("count");
  node["count"].Check(count >= 2 && count <= limits::kMaxCameras,
                      "count must be in [2, " + std::to_string(limits::kMaxCameras) + "]");
  const Eigen::Vector2d from = Pair(node["from"]);
  const Eigen::Vector2d to = Pair(node["to"]);
  node["from"].Check(inflated.IsFree(from), "is not in free space");
  node["to"].Check(inflated.IsFree(to), "is not in free space");
  node["to"].Check((to - from).norm() > 0.0, "must differ from 'from'");
  const double clearance = node.Get<double>("min_clearance", 0.5);
  node.Check(clearance >= 0.0 && clearance <= kMaxClearanceM, "min_clearance must be in [0, 10] m");
  const double max_offset = node.Get<double>("max_offset", 2.0);
  node.Check(max_offset >= 0.0 && max_offset <= kMaxClearanceM, "max_offset must be in [0, 10] m");
  const auto route = PlanGridPath(inflated, from, to);
  node.Check(route.has_value() && route->size() >= 2, "no path from 'from' to 'to'");
  const std::vector<Eigen::Vector2d>& path = *route;
  const double length = PolylineLength(path);
  const double step =
      std::max(inflated.metres_per_pixel().minCoeff() / 2.0, max_offset / kMaxOffsetSteps);
  std::vector<Eigen::Vector2d> nodes;
  std::size_t segment = 0;  // path[segment] -> path[segment + 1] holds arc length `done`
  double done = 0.0;        // arc length at path[segment]
  for (int k = 0; k < count; ++k) {
    const double s = length * (static_cast<double>(k) / (count - 1));
    while (segment + 2 < path.size() && done + (path[segment + 1] - path[segment]).norm() < s) {
      done += (path[segment + 1] - path[segment]).norm();
      ++segment;
    }
    const Eigen::Vector2d a = path[segment], b = path[segment + 1];
    const double ab = (b - a).norm();
    const Eigen::Vector2d along =
        ab > 0.0 ? Eigen::Vector2d((b - a) / ab) : Eigen::Vector2d::UnitX();
    const Eigen::Vector2d centre = a + along * std::clamp(s - done, 0.0, ab);
    const Eigen::Vector2d across(-along.y(), along.x());
    // The corridor's middle here: the point of largest clearance across the path (capped at
    // the search's reach; ties to the one nearer the path).
    std::optional<Eigen::Vector2d> found;
    double best = -1.0;
    for (double d = 0.0; d <= max_offset + 1e-12; d += step) {
      for (const double side : {1.0, -1.0}) {
        const Eigen::Vector2d p = centre + side * d * across;
        if (!inflated.IsFree(p)) continue;
        const double c = inflated.Clearance(p, max_offset + clearance);
        if (c >= clearance && c > best + 1e-9) {
          best = c;
          found = p;
        }
      }
    }
    if (!found) {
      std::ostringstream m;
      m << "node " << k << " at (" << centre.x() << ", " << centre.y()
        << ") has no point with clearance " << clearance << " m within " << max_offset
        << " m across the corridor";
      node.Fail(m.str());
    }
    nodes.push_back(*found);
  }
  return nodes;
}

// Replaces each straight edge by its A* path on the inflated plan and drops
// edges with no path.
CameraGraph RouteEdges(const CameraGraph& straight, const FloorPlan& inflated) {
  CameraGraph graph;
  graph.nodes = straight.nodes;
  for (const GraphEdge& e : straight.edges) {
    const auto path = PlanGridPath(inflated, graph.nodes[e.a], graph.nodes[e.b]);
    if (!path) continue;
    graph.edges.push_back(GraphEdge{e.a, e.b, PolylineLength(*path), *path});
  }
  return graph;
}

// Depth-first order from `first`, nearest neighbour first.
std::vector<int> DepthFirstOrder(const CameraGraph& graph, int first) {
  std::vector<int> order;
  std::vector<bool> seen(graph.nodes.size(), false);
  std::vector<int> stack = {first};
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    if (seen[u]) continue;
    seen[u] = true;
    order.push_back(u);
    std::vector<std::pair<double, int>> next;
    for (int e : graph.EdgesOf(u)) {
      const int v = graph.edges[e].a == u ? graph.edges[e].b : graph.edges[e].a;
      if (!seen[v]) next.push_back({graph.edges[e].length, v});
    }
    // Pushed farthest first so the nearest is visited next.
    std::sort(next.rbegin(), next.rend());
    for (const auto& [length, v] : next) stack.push_back(v);
  }
  return order;
}

void ParseVisitRoute(const ConfigNode& root, Scenario* s) {
  const CameraGraph& graph = *s->graph;
  std::vector<int> visit;
  s->laps = 1;
  if (const auto route = root.Optional("route")) {
    route->ExpectMap();
    route->ExpectKeys({"laps", "visit"});
    s->laps = route->Get<int>("laps", 1);
    (*route)["laps"].Check(s->laps >= 1 && s->laps <= limits::kMaxLaps,
                           "laps must be in [1, " + std::to_string(limits::kMaxLaps) + "]");
    if (const auto v = route->Optional("visit")) {
      if (!(v->IsScalar() && v->As<std::string>() == "all")) {
        visit = v->As<std::vector<int>>();
        v->Check(!visit.empty(), "expected 'all' or a non-empty list of node ids");
        for (int id : visit) {
          v->Check(id >= 0 && id < static_cast<int>(graph.nodes.size()),
                   "node id " + std::to_string(id) + " out of range");
        }
      }
    }
  }
  if (visit.empty()) visit = DepthFirstOrder(graph, 0);
  // The lap returns to where it began, so laps chain.
  visit.push_back(visit.front());
  std::vector<int> sequence = {visit.front()};
  for (std::size_t i = 1; i < visit.size(); ++i) {
    const std::vector<int> leg = graph.ShortestPath(sequence.back(), visit[i]);
    sequence.insert(sequence.end(), leg.begin() + 1, leg.end());
  }
  const std::vector<Eigen::Vector2d> polyline = graph.Polyline(sequence);
  s->lap.assign(polyline.begin() + 1, polyline.end());
  const Eigen::Vector2d first = polyline.front();
  const Eigen::Vector2d toward =
      polyline.size() > 1 ? polyline[1] : first + Eigen::Vector2d::UnitX();
  s->start = Pose2{first.x(), first.y(),
                   WrapAngle(std::atan2(toward.y() - first.y(), toward.x() - first.x()))};
}

}  // namespace

void BuildGeneratedWorld(const ConfigNode& root, const CameraModel& lens, double look_at_height,
                         Scenario* s) {
  const ConfigNode world = root["world"];
  const std::string type = world.Get<std::string>("type");
  const CameraPlacement placement = ParsePlacement(root, lens, look_at_height);
  std::vector<Eigen::Vector2d> nodes;
  std::shared_ptr<FloorPlan> plan;
  if (type == "random_graph") {
    world.ExpectKeys({"type", "graph", "nodes", "extent", "min_spacing", "seed"});
    const int n = world.Get<int>("nodes");
    world["nodes"].Check(n >= 2 && n <= limits::kMaxCameras,
                         "nodes must be in [2, " + std::to_string(limits::kMaxCameras) + "]");
    const Eigen::Vector2d extent = Pair(world["extent"]);
    world["extent"].Check(extent.x() > 0 && extent.y() > 0, "extent must be positive");
    const double spacing = world.Get<double>("min_spacing", 3.0);
    ValidateAt(world, [&] {
      try {
        nodes = RandomNodes(n, extent, spacing,
                            static_cast<std::uint64_t>(world.Get<std::int64_t>("seed", 0)));
      } catch (const std::runtime_error& e) {
        throw std::invalid_argument(e.what());
      }
    });
    s->graph = MakeGraph(world, nodes);
  } else {
    world.ExpectKeys({"type", "image", "metres_per_pixel", "origin", "robot_radius", "threshold",
                      "coarsen", "nodes", "random_nodes", "corridor_nodes", "graph", "seed"});
    const ConfigNode image = world["image"];
    const std::filesystem::path image_path = image.As<std::string>();
    const std::filesystem::path file =
        image_path.is_absolute() ? image_path : s->source.parent_path() / image_path;
    image.Check(std::filesystem::is_regular_file(file), "image '" + file.string() + "' not found");
    s->inputs.push_back(file);
    const Eigen::Vector2d mpp = Pair(world["metres_per_pixel"]);
    world["metres_per_pixel"].Check(mpp.x() > 0 && mpp.y() > 0, "must be positive");
    const Eigen::Vector2d origin =
        world.Has("origin") ? Pair(world["origin"]) : Eigen::Vector2d::Zero();
    world.Check(origin.allFinite(), "origin must be finite");
    const int threshold = world.Get<int>("threshold", 128);
    world.Check(threshold >= 1 && threshold <= 255, "threshold must be 1..255");
    const int coarsen = world.Get<int>("coarsen", 1);
    world.Check(coarsen >= 1 && coarsen <= 16, "coarsen must be 1..16");
    plan = std::make_shared<FloorPlan>(
        FloorPlan::Load(file, mpp, origin, threshold).Coarsened(coarsen));
    const double radius = world.Get<double>("robot_radius", 0.3);
    world.Check(radius >= 0.0, "robot_radius must be >= 0");
    const FloorPlan inflated = plan->Inflated(radius);
    world.Check(int{world.Has("nodes")} + int{world.Has("random_nodes")} +
                        int{world.Has("corridor_nodes")} ==
                    1,
                "give exactly one of 'nodes', 'random_nodes' and 'corridor_nodes'");
    if (const auto list = world.Optional("nodes")) {
      list->Check(list->IsSequence() && list->size() >= 2, "expected at least two [x, y]");
      for (std::size_t i = 0; i < list->size(); ++i) {
        const Eigen::Vector2d p = Pair(list->at(i));
        list->at(i).Check(inflated.IsFree(p), "node is not in free space (robot radius " +
                                                  std::to_string(radius) + " m)");
        nodes.push_back(p);
      }
    } else if (world.Has("random_nodes")) {
      nodes = RandomFreeNodes(world["random_nodes"], inflated);
    } else {
      nodes = CorridorNodes(world["corridor_nodes"], inflated);
    }
    s->graph = RouteEdges(MakeGraph(world, nodes), inflated);
    s->floor_plan = plan;
  }
  world.Check(s->graph->IsConnected(), "the camera graph is not connected");

  std::mt19937_64 rng(static_cast<std::uint64_t>(world.Get<std::int64_t>("seed", 0)) ^
                      0x63616d6572617321ull);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    ValidateAt(world, [&] {
      try {
        s->cameras.push_back(
            PlaceCamera(static_cast<int>(i), nodes[i], placement, rng, plan.get()));
      } catch (const std::runtime_error& e) {
        throw std::invalid_argument(e.what());
      }
    });
  }
  ParseVisitRoute(root, s);
}

}  // namespace camnet::scenario_parts
