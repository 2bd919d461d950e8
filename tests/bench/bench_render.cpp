// Render time of one 640x480 image of the paper target (target: <= 30 ms single-threaded).
//
//   cmake --build build/<dir> --target bench_render && build/<dir>/bench/bench_render
//
// BM_Render: a camera already seen (its distortion maps and background cached), the target
// 1.5-2.5 m away, default options (3x3 supersampling, blur, exposure, noise). BM_FirstImage:
// a camera never seen before, which builds its maps and background first. Both with OpenCV's
// thread pool off (cv::setNumThreads(1)), so the time is one core's.

#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/sim/renderer.h"
#include "camnet/target/target_config.h"

namespace camnet {
namespace {

CameraModel BenchCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.params << 790.0, 787.0, 322.4, 238.1, -0.12, 0.06, 4e-4, -3e-4, 0.0;
  return camera;
}

TargetModel PaperTarget() {
  return LoadTarget(std::filesystem::path(CAMNET_SOURCE_DIR) / "config" / "target_paper.yaml");
}

// Views from the sector bisectors and in between, at 1.5, 2.0 and 2.5 m.
std::vector<Eigen::Isometry3d> BenchPoses() {
  const Eigen::Vector3d centre(0.0, 0.0, 0.49);
  std::vector<Eigen::Isometry3d> poses;
  int i = 0;
  for (const double azimuth_deg : {50.0, 160.0, 290.0, 20.0, 130.0, 250.0}) {
    const double a = azimuth_deg * M_PI / 180.0;
    const double d = 1.5 + 0.5 * (i++ % 3);
    const Eigen::Vector3d position =
        centre + Eigen::Vector3d(d * std::cos(a), d * std::sin(a), 0.4);
    const Eigen::Vector3d z = (centre - position).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Isometry3d T_robot_cam = Eigen::Isometry3d::Identity();
    T_robot_cam.linear() << x, z.cross(x), z;
    T_robot_cam.translation() = position;
    poses.push_back(T_robot_cam.inverse());
  }
  return poses;
}

void BM_Render(benchmark::State& state) {
  // Single-threaded: OpenCV would otherwise spread each resize/remap/blur over its pool.
  cv::setNumThreads(1);
  const Renderer renderer(PaperTarget(), RenderOptions{});
  const CameraModel camera = BenchCamera();
  const std::vector<Eigen::Isometry3d> poses = BenchPoses();
  renderer.Render(camera, poses[0], 0);  // builds the camera's maps and background
  std::uint64_t seed = 1;
  for (auto _ : state) {
    RenderedImage image = renderer.Render(camera, poses[seed % poses.size()], seed);
    benchmark::DoNotOptimize(image.pixels.data());
    ++seed;
  }
}
BENCHMARK(BM_Render)->Unit(benchmark::kMillisecond);

void BM_FirstImage(benchmark::State& state) {
  cv::setNumThreads(1);
  const TargetModel target = PaperTarget();
  const std::vector<Eigen::Isometry3d> poses = BenchPoses();
  CameraModel camera = BenchCamera();
  for (auto _ : state) {
    state.PauseTiming();
    const Renderer renderer(target, RenderOptions{});
    camera.params[kIndexCx] += 1e-3;  // a new camera every time
    state.ResumeTiming();
    RenderedImage image = renderer.Render(camera, poses[0], 1);
    benchmark::DoNotOptimize(image.pixels.data());
  }
}
BENCHMARK(BM_FirstImage)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
}  // namespace camnet
