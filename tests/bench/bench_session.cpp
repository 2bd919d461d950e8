// Latency of the online mapping session per event (camnet/pipeline/mapping_session.h), as a robot
// feeding `camnet online` sees it, and the live smoother's warm-started re-solve.
//
//   BM_SessionEvents/<cameras>: the session replays a simulated run (the office, 7 cameras, or
//     a random Delaunay graph of 100 camera nodes, fast observation path), then keeps being fed
//     steady-state events: a zero odometry step and a detection of a mapped camera (the run's
//     last one, re-stamped), alternately. Each timed event is measured alone: counters
//     odometry_mean_us / odometry_max_us and detection_mean_us / detection_max_us (a detection
//     event is the target's pose from its corners, C_w with the calibration's share, and the
//     EKF update). The replay itself is not timed.
//   BM_SmootherResolve: the live smoother of the office run (every image after calibration,
//     corners, intrinsics free) re-solved after the run, warm-started from its last answer.
//
//   build/release/bench/bench_session
// Figures: docs/performance.md.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "camnet/pipeline/mapping_session.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

// 100 camera nodes on a random Delaunay graph, visited once each.
fs::path HundredCameraScenario() {
  const fs::path file = fs::temp_directory_path() / "camnet_bench_session_100.yaml";
  std::ofstream(file) << "name: graph100\nseed: 1\ntarget: " << CAMNET_SOURCE_DIR
                      << "/config/target_paper.yaml\n"
                         "world:\n  type: random_graph\n  graph: delaunay\n  nodes: 100\n"
                         "  extent: [90, 90]\n  min_spacing: 6\n  seed: 4\n"
                         "calibration:\n  manoeuvre: rotation\n  images: 30\n"
                         "route:\n  laps: 1\n  visit: all\n";
  return file;
}

const Dataset& CachedDataset(int cameras) {
  static std::map<int, Dataset> cache;
  auto it = cache.find(cameras);
  if (it == cache.end()) {
    const fs::path scenario = cameras == 7 ? fs::path(CAMNET_SOURCE_DIR) / "config" / "office.yaml"
                                           : HundredCameraScenario();
    it = cache.emplace(cameras, RunScenario(LoadScenario(scenario), 1).dataset).first;
  }
  return it->second;
}

void Replay(const Dataset& dataset, MappingSession* session) {
  const std::vector<ImageObservation>& detections = *dataset.detections;
  std::size_t next = 0;
  for (const OdometryRecord& record : dataset.odometry) {
    for (; next < detections.size() && detections[next].t_ns < record.t_ns; ++next) {
      session->AddDetections(detections[next]);
    }
    session->AddOdometry(record);
  }
  for (; next < detections.size(); ++next) session->AddDetections(detections[next]);
}

double Microseconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

void BM_SessionEvents(benchmark::State& state) {
  const Dataset& dataset = CachedDataset(static_cast<int>(state.range(0)));
  MappingSession session(SessionSetupOf(dataset, {}), SessionOptions{});
  Replay(dataset, &session);
  // The run's last detection of a mapped camera, fed again and again at later times.
  ImageObservation detection;
  for (auto it = dataset.detections->rbegin(); it != dataset.detections->rend(); ++it) {
    if (session.Filter().HasCamera(it->cam)) {
      detection = *it;
      break;
    }
  }
  std::int64_t t_ns = std::max(session.TimeNs(), dataset.odometry.back().t_ns);
  double odometry_sum = 0.0, odometry_max = 0.0, detection_sum = 0.0, detection_max = 0.0;
  std::int64_t n = 0;
  for (auto _ : state) {
    t_ns += 1'000'000;
    auto start = std::chrono::steady_clock::now();
    session.AddOdometry(OdometryRecord{t_ns, Pose2{}});
    const double odometry_us = Microseconds(start);
    detection.t_ns = t_ns;
    start = std::chrono::steady_clock::now();
    session.AddDetections(detection);
    const double detection_us = Microseconds(start);
    odometry_sum += odometry_us;
    odometry_max = std::max(odometry_max, odometry_us);
    detection_sum += detection_us;
    detection_max = std::max(detection_max, detection_us);
    ++n;
  }
  state.counters["cameras"] = static_cast<double>(session.Filter().Cameras().size());
  state.counters["odometry_mean_us"] = odometry_sum / n;
  state.counters["odometry_max_us"] = odometry_max;
  state.counters["detection_mean_us"] = detection_sum / n;
  state.counters["detection_max_us"] = detection_max;
}
BENCHMARK(BM_SessionEvents)->Arg(7)->Arg(100)->Unit(benchmark::kMicrosecond)->Iterations(2000);

void BM_SmootherResolve(benchmark::State& state) {
  const Dataset& dataset = CachedDataset(7);
  SessionOptions options;
  options.live_smoother = true;
  options.resolve_on_new_camera = false;  // one solve at the end, then the timed warm ones
  MappingSession session(SessionSetupOf(dataset, {}), options);
  Replay(dataset, &session);
  session.RequestSolve();  // cold: from the odometry, not timed
  for (auto _ : state) session.RequestSolve();
  const SmootherSummary* s = session.LastResolve();
  state.counters["iterations"] = s->iterations;
  state.counters["solve_s"] = s->solve_seconds;
  state.counters["covariance_s"] = s->covariance_seconds;
  state.counters["corners"] = s->num_corner_residuals;
}
BENCHMARK(BM_SmootherResolve)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace camnet
