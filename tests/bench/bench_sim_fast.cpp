// Fast observation path throughput: images (and tags) per second of
// FastObservationSource, the visibility check the simulator runs for every
// camera at every step, and a whole office run.
//
//   cmake -S . -B build -G Ninja -DCAMNET_BUILD_BENCHMARKS=ON
//   cmake --build build --target bench_sim_fast && build/bench/bench_sim_fast

#include <benchmark/benchmark.h>

#include <filesystem>

#include "camnet/sim/fast_observation_source.h"
#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"

namespace camnet {
namespace {

const std::filesystem::path kSource = CAMNET_SOURCE_DIR;

const Scenario& Office() {
  static const Scenario s = LoadScenario(kSource / "config" / "office.yaml");
  return s;
}

// Camera 0 of the office with the robot under it, turned so the most tags
// (two panels) face the lens.
struct View {
  TargetModel target = LoadTarget(Office().target_config);
  WorldCamera camera = Office().cameras[0];
  Pose2 robot{6.0, 8.0, 0.0};
  View() {
    const VisibilityModel model(target, Office().options.observation.visibility);
    std::size_t best = 0;
    for (int k = 0; k < 72; ++k) {
      const Pose2 p{robot.x, robot.y, WrapAngle(k * 5.0 * 3.14159265358979 / 180.0)};
      const std::size_t n = model.Visible(camera, Lift(p)).size();
      if (n > best) {
        best = n;
        robot = p;
      }
    }
  }
};

void BM_FastObservation(benchmark::State& state) {
  const View v;
  const FastObservationSource source({v.camera}, v.target, Office().options.observation);
  ObservationRequest r{v.camera.id, 0, v.robot, 1};
  std::size_t tags = 0;
  for (auto _ : state) {
    ++r.seed;
    const ImageObservation obs = source.Observe(r);
    tags += obs.tags.size();
    benchmark::DoNotOptimize(obs.tags.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["tags_per_image"] =
      benchmark::Counter(static_cast<double>(tags) / static_cast<double>(state.iterations()));
  state.counters["tags_per_s"] =
      benchmark::Counter(static_cast<double>(tags), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FastObservation);

// The scheduling question "does camera c see the target now?" for all seven
// cameras at poses along the route (most see nothing).
void BM_VisibilityAllCameras(benchmark::State& state) {
  const View v;
  const VisibilityModel model(v.target, Office().options.observation.visibility);
  const std::vector<Pose2> steps = StepsThroughWaypoints(Office().start, Office().lap, 0.1);
  std::vector<Pose2> poses;
  Pose2 p = Office().start;
  for (const Pose2& s : steps) poses.push_back(p = Compose(p, s));
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d T = Lift(poses[i++ % poses.size()]);
    for (const WorldCamera& c : Office().cameras)
      benchmark::DoNotOptimize(model.Visible(c, T).size());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(Office().cameras.size()));
}
BENCHMARK(BM_VisibilityAllCameras);

void BM_OfficeRun(benchmark::State& state) {
  for (auto _ : state) {
    const ScenarioRun run = RunScenario(Office(), 1);
    benchmark::DoNotOptimize(run.summary.images);
  }
}
BENCHMARK(BM_OfficeRun)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace camnet
