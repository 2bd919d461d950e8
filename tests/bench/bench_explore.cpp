// The planner's time per decision against the size of the world (docs/exploration.md): each
// strategy's Next on a random Delaunay or complete graph of N nodes explored halfway (the
// robot at the latest node found, a camera just mapped there), the belief an EKF holding a
// camera per mapped node, as it would in the loop. The adaptive strategy is timed at
// horizons 1-3 (its forecasts grow with the candidates and the map's size).
//
//   build/release/bench/bench_explore

#include <benchmark/benchmark.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/explore/adaptive_strategy.h"
#include "camnet/explore/strategy.h"
#include "camnet/geometry/pose3.h"
#include "camnet/target/target_config.h"
#include "camnet/world/camera_graph.h"
#include "camnet/world/world_camera.h"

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

// The half-explored graph with what the adaptive strategy reads: an EKF that drove node to
// node in the order they were found and mapped the camera over each, the places seen from
// their cameras, the cameras' intrinsics (1 % focal, 2 px principal point uncertain).
struct Belief {
  ExplorationState state;
  std::unique_ptr<Ekf> ekf;
};

Belief HalfExploredWithBelief(const CameraGraph& world) {
  Belief b;
  b.state = HalfExplored(world);
  b.state.network_size = static_cast<int>(world.nodes.size());
  const TargetModel target =
      LoadTarget(std::string(CAMNET_SOURCE_DIR) + "/config/target_paper.yaml");
  std::vector<int> order;
  for (const auto& [cam, node] : b.state.camera_node) order.push_back(node);
  Pose2 robot{world.nodes[0].x(), world.nodes[0].y(), 0.0};
  b.ekf = std::make_unique<Ekf>(robot, Mat3::Zero(), 0);
  std::int64_t t = 0;
  const OdometryModel odometry{OdometryNoise{}};
  for (int node : order) {
    const Eigen::Vector2d p = world.nodes[node];
    if (node != 0) {
      const double heading = std::atan2(p.y() - robot.y, p.x() - robot.x);
      const Pose2 next{p.x(), p.y(), heading};
      const Pose2 step = Between(robot, next);
      b.ekf->Propagate(t += 1000000000LL, step, odometry.IncrementCovariance(step));
      robot = next;
    }
    // The camera 1.5 m from the place at the first azimuth from which the target is decoded.
    Pose3 camera = Pose3::Identity(), z = Pose3::Identity();
    std::optional<VisitNoise> noise;
    for (int k = 0; k < 8 && !noise; ++k) {
      const double a = k * 0.7853981633974483;
      camera = LookAtPose(Vec3(p.x() + 1.5 * std::cos(a), p.y() + 1.5 * std::sin(a), 2.1),
                          Vec3(p.x(), p.y(), 0.5));
      z = PredictVisitMeasurement(robot, camera);
      noise = PredictVisitNoise(DefaultWebcam(), std::nullopt, target, z, 0.3);
    }
    if (!noise) throw std::runtime_error("no azimuth sees the target");
    Observation o;
    o.measurement.cam = node;
    o.measurement.t_ns = t;
    o.measurement.T_cam_robot = z;
    o.measurement.covariance = noise->per_image;
    b.ekf->AddCamera(o, nullptr);
    b.state.node_pose[node] = robot;
    b.state.node_in_camera[node] = z;
    KnownIntrinsics k;
    k.camera = DefaultWebcam();
    k.covariance.diagonal().head<4>() << 62.4, 62.4, 4.0, 4.0;
    b.state.intrinsics[node] = k;
  }
  return b;
}

void BM_AdaptiveDecision(benchmark::State& state, bool complete) {
  const int n = static_cast<int>(state.range(0));
  const int horizon = static_cast<int>(state.range(1));
  const double extent = std::sqrt(50.0 * n);
  const std::vector<Eigen::Vector2d> nodes = RandomNodes(n, {extent, extent}, 5.0, 1);
  const CameraGraph world = complete ? CompleteGraph(nodes) : DelaunayGraph(nodes);
  const Belief belief = HalfExploredWithBelief(world);
  AdaptiveOptions options;
  options.horizon = horizon;
  const auto target = std::make_shared<const TargetModel>(
      LoadTarget(std::string(CAMNET_SOURCE_DIR) + "/config/target_paper.yaml"));
  std::unique_ptr<Strategy> strategy = MakeAdaptiveStrategy(target, options);
  for (auto _ : state) benchmark::DoNotOptimize(strategy->Next(belief.state, *belief.ekf));
  state.counters["nodes"] = n;
  state.counters["mapped"] = static_cast<double>(belief.state.camera_node.size());
  state.counters["horizon"] = horizon;
}

BENCHMARK_CAPTURE(BM_AdaptiveDecision, delaunay, false)
    ->ArgsProduct({{10, 20, 30, 40, 50}, {1, 2, 3}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AdaptiveDecision, complete, true)
    ->ArgsProduct({{10, 30, 50}, {1, 2}})
    ->Unit(benchmark::kMillisecond);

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
