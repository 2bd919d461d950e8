// One EKF update (relative-pose measurement of one camera) for 10, 100 and 1000 mapped cameras,
// next to the time to copy the covariance P once. The update touches the robot and one camera
// block of H and adds rank-6 terms to P in one pass, so its time should stay within a small
// factor (<= 4) of one copy of P as n grows, instead of growing like n^3 (dense (I-KH)P(I-KH)^T).
//
// Counters (thread CPU time, so other processes on a shared machine distort them less):
// update_ms, copy_ms (one copy of P, measured beside the update on the same state) and
// update_per_copy (the ratio the acceptance criterion is about).

#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/rpy.h"

namespace camnet {
namespace {

Mat6 MeasurementCovariance() {
  Vec6 sd;
  sd << 0.004, 0.004, 0.012, 0.004, 0.004, 0.002;
  return sd.cwiseAbs2().asDiagonal();
}

// A filter whose robot has walked past `num_cameras` cameras, each added from one detection,
// so P is dense: every camera is correlated with the robot and with every other camera.
Ekf MakeFilter(int num_cameras, std::mt19937_64& rng) {
  EkfOptions options;
  options.gate_chi2 = std::numeric_limits<double>::infinity();  // time every update
  Ekf ekf(Pose2{0.0, 0.0, 0.0}, Mat3::Zero(), 0, options);
  ekf.ReserveCameras(num_cameras);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int cam = 0; cam < num_cameras; ++cam) {
    ekf.Propagate(cam + 1, Pose2{0.5, 0.0, 0.05}, Eigen::Vector3d(1e-4, 2e-5, 1e-4).asDiagonal());
    RelativePoseMeasurement z;
    z.cam = cam;
    Vec6 xyz_rpy;
    xyz_rpy << 2.0 + 0.1 * noise(rng), 0.3 * noise(rng), 2.2, -2.2, 0.1 * noise(rng), 1.6;
    // xyz_rpy is T_robot_cam: a camera about 2 m ahead and 2.2 m up, looking back and down.
    z.T_cam_robot = Inverse(FromXyzRpy(xyz_rpy));
    z.covariance = MeasurementCovariance();
    ekf.AugmentCamera(z);
  }
  return ekf;
}

// Measurements near the current prediction, one per camera, cycled through by the benchmark.
std::vector<RelativePoseMeasurement> MakeMeasurements(const Ekf& ekf, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<RelativePoseMeasurement> zs;
  for (int cam : ekf.Cameras()) {
    RelativePoseMeasurement z;
    z.cam = cam;
    Vec6 nu;
    for (int i = 0; i < 6; ++i) nu[i] = 0.003 * noise(rng);
    z.T_cam_robot = BoxPlus(Inverse(ekf.CameraPose(cam)) * Lift(ekf.RobotPose()), nu);
    z.covariance = MeasurementCovariance();
    zs.push_back(z);
  }
  return zs;
}

// CPU time of this thread: on a shared machine, wall time mostly measures the other processes.
double ThreadCpuMilliseconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double CopyMilliseconds(const Ekf& ekf, Eigen::MatrixXd& destination, int repetitions) {
  const double start = ThreadCpuMilliseconds();
  for (int i = 0; i < repetitions; ++i) {
    destination = ekf.State().Covariance();
    benchmark::DoNotOptimize(destination.data());
    benchmark::ClobberMemory();
  }
  return (ThreadCpuMilliseconds() - start) / repetitions;
}

void BM_EkfUpdate(benchmark::State& state) {
  std::mt19937_64 rng(42);
  Ekf ekf = MakeFilter(static_cast<int>(state.range(0)), rng);
  const std::vector<RelativePoseMeasurement> zs = MakeMeasurements(ekf, rng);
  Eigen::MatrixXd copy(ekf.State().Dim(), ekf.State().Dim());
  const int repetitions = state.range(0) >= 1000 ? 20 : 2000;
  // Fault the destination's pages in before anything is timed (a zero fill may be turned into
  // calloc, which leaves the pages untouched), then warm up with one copy.
  copy.setConstant(1.0);
  CopyMilliseconds(ekf, copy, 1);

  std::size_t next = 0;
  const double start = ThreadCpuMilliseconds();
  for (auto _ : state) {
    benchmark::DoNotOptimize(ekf.Update(zs[next]));
    next = (next + 37) % zs.size();
  }
  const double update_ms =
      (ThreadCpuMilliseconds() - start) / static_cast<double>(state.iterations());
  const double copy_ms = CopyMilliseconds(ekf, copy, repetitions);
  state.counters["dim"] = ekf.State().Dim();
  state.counters["update_ms"] = update_ms;
  state.counters["copy_ms"] = copy_ms;
  state.counters["update_per_copy"] = update_ms / copy_ms;
}
BENCHMARK(BM_EkfUpdate)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_CopyCovariance(benchmark::State& state) {
  std::mt19937_64 rng(42);
  const Ekf ekf = MakeFilter(static_cast<int>(state.range(0)), rng);
  Eigen::MatrixXd copy = Eigen::MatrixXd::Constant(ekf.State().Dim(), ekf.State().Dim(), 1.0);
  copy = ekf.State().Covariance();  // warm-up
  for (auto _ : state) {
    copy = ekf.State().Covariance();
    benchmark::DoNotOptimize(copy.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CopyCovariance)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace camnet
