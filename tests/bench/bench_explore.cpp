// The planner's time per decision against the size of the world (docs/exploration.md): each
// strategy's Next on a random Delaunay or complete graph of N nodes explored halfway (the
// robot at the latest node found, a camera just mapped there), the belief an EKF holding a
// camera per mapped node, as it would in the loop.
//
//   build/release/bench/bench_explore

#include <benchmark/benchmark.h>

#include <string>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/explore/strategy.h"
#include "camnet/world/camera_graph.h"

namespace camnet {
namespace {

// The graph explored depth-first by node (every edge at a visited node known, those between
// visited nodes driven) until half the nodes are visited.
ExplorationState HalfExplored(const CameraGraph& world) {
  ExplorationState s;
  const int n = static_cast<int>(world.nodes.size());
  std::vector<bool> visited(n, false);
  const auto visit = [&](int node) {
    std::vector<EdgeAtNode> edges;
    for (int e : world.EdgesOf(node)) edges.push_back({e, world.edges[e].length});
    s.graph.Visit(node, edges);
    visited[node] = true;
    for (int e : world.EdgesOf(node)) {
      const int other = world.edges[e].a == node ? world.edges[e].b : world.edges[e].a;
      if (visited[other] && other != node) s.graph.Drove(e, other, node);
    }
    s.camera_node[node] = node;
    s.node = node;
  };
  std::vector<int> stack = {0};
  int count = 0;
  while (!stack.empty() && count < n / 2) {
    const int node = stack.back();
    stack.pop_back();
    if (visited[node]) continue;
    visit(node);
    ++count;
    for (int e : world.EdgesOf(node)) {
      const int other = world.edges[e].a == node ? world.edges[e].b : world.edges[e].a;
      if (!visited[other]) stack.push_back(other);
    }
  }
  s.origin_node = 0;
  s.new_camera = s.node;
  s.decisions = count;
  return s;
}

void BM_Decision(benchmark::State& state, const std::string& strategy_name, bool complete) {
  const int n = static_cast<int>(state.range(0));
  const double extent = std::sqrt(50.0 * n);
  const std::vector<Eigen::Vector2d> nodes = RandomNodes(n, {extent, extent}, 5.0, 1);
  const CameraGraph world = complete ? CompleteGraph(nodes) : DelaunayGraph(nodes);
  const ExplorationState explored = HalfExplored(world);
  Ekf belief(Pose2{}, Mat3::Identity() * 1e-4, 0);
  std::unique_ptr<Strategy> strategy = MakeHeuristicStrategy(strategy_name);
  for (auto _ : state) {
    // A fresh strategy state per decision would time its construction too: the return
    // strategies keep only the anchor, so one instance decides the same way each time.
    benchmark::DoNotOptimize(strategy->Next(explored, belief));
  }
  state.counters["nodes"] = n;
  state.counters["edges"] = static_cast<double>(world.edges.size());
}

#define CAMNET_BENCH_STRATEGY(name, complete)                        \
  BENCHMARK_CAPTURE(BM_Decision, name##_##complete, #name, complete) \
      ->DenseRange(10, 50, 10)                                       \
      ->Unit(benchmark::kMicrosecond)

CAMNET_BENCH_STRATEGY(depth, false);
CAMNET_BENCH_STRATEGY(nearest, false);
CAMNET_BENCH_STRATEGY(origin, false);
CAMNET_BENCH_STRATEGY(depth, true);
CAMNET_BENCH_STRATEGY(nearest, true);
CAMNET_BENCH_STRATEGY(origin, true);

}  // namespace
}  // namespace camnet
