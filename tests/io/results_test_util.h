#pragma once
// Mapping results with every part filled from a seeded generator, for the results tests.

#include <unistd.h>

#include <Eigen/QR>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "camnet/io/results.h"

namespace camnet::testing {

inline std::filesystem::path FreshResultsDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("camnet_results_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string ReadAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteAll(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

// A random symmetric positive definite matrix with standard deviations in [lo, hi].
template <int N>
Eigen::Matrix<double, N, N> RandomSpd(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix<double, N, N> A;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = unit(rng);
  const Eigen::Matrix<double, N, N> Q =
      Eigen::HouseholderQR<Eigen::Matrix<double, N, N>>(A).householderQ();
  Eigen::Matrix<double, N, 1> sd;
  for (int i = 0; i < N; ++i) sd[i] = lo + (hi - lo) * 0.5 * (unit(rng) + 1.0);
  Eigen::Matrix<double, N, N> C = Q * sd.cwiseAbs2().asDiagonal() * Q.transpose();
  // Exactly symmetric, as the writers' checks allow only rounding-level asymmetry.
  return 0.5 * (C + C.transpose());
}

inline MapEstimate RandomMap(std::mt19937_64& rng, const std::string& source, bool intrinsics) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  MapEstimate map;
  map.source = source;
  std::int64_t t_ns = 1'000'000'007;
  for (int i = 0; i < 40; ++i) {
    t_ns += 1 + static_cast<std::int64_t>((unit(rng) + 1.0) * 2e8);
    map.trajectory.push_back(
        {t_ns, Pose2{30 * unit(rng), 1e-3 * unit(rng), WrapAngle(std::numbers::pi * unit(rng))}});
  }
  map.final_robot.t_ns = map.trajectory.back().t_ns;
  map.final_robot.pose = map.trajectory.back().pose;
  map.final_robot.covariance = RandomSpd<3>(rng, 1e-3, 0.5);
  for (int cam : {0, 2, 5}) {
    CameraPoseEstimate c;
    c.cam = cam;
    c.t_added_ns = 2'000'000'000 + cam;
    c.T_world_cam.linear() =
        Eigen::AngleAxisd(std::numbers::pi * unit(rng),
                          Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized())
            .toRotationMatrix();
    c.T_world_cam.translation() = Eigen::Vector3d(20 * unit(rng), 20 * unit(rng), 2.25);
    c.covariance = RandomSpd<6>(rng, 1e-4, 0.2);
    c.num_accepted = 10 + cam;
    c.num_rejected = cam % 2;
    if (intrinsics && cam != 2) {
      CameraCalibrationFile f;
      f.camera.width = 640;
      f.camera.height = 480;
      f.camera.params << 790 + unit(rng), 786 + unit(rng), 324 + unit(rng), 236 + unit(rng), -0.08,
          0.05, 8e-4, -5e-4, 0.0;
      IntrinsicsVector sd;
      sd << 2, 2, 1, 1, 1e-3, 1e-3, 1e-4, 1e-4, 0;
      f.param_std = sd;
      f.rms_px = 0.31;
      f.num_images = 30;
      f.camera_name = "cam" + std::to_string(cam);
      c.intrinsics = f;
    }
    map.cameras.push_back(c);
  }
  return map;
}

inline MappingResults RandomResults(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  MappingResults r;
  r.dataset_name = "office seed 7";
  r.estimate = RandomMap(rng, "ekf", true);
  r.dead_reckoning = RandomMap(rng, "dead_reckoning", false);
  for (int i = 0; i < 25; ++i) {
    InnovationRecord rec;
    rec.cam = (i * 3) % 7;
    rec.t_ns = 3'000'000'000 + 1000 * (i / 2);  // two detections share each time
    rec.accepted = i % 5 != 0;
    rec.chi2 = 30.0 * (unit(rng) + 1.0);
    for (int k = 0; k < 6; ++k) {
      rec.innovation[k] = 1e-2 * unit(rng);
      rec.whitened_innovation[k] = 3 * unit(rng);
    }
    r.innovations.push_back(rec);
  }
  // A back-end without online innovations reports NaN.
  r.innovations[4].chi2 = std::numeric_limits<double>::quiet_NaN();
  r.innovations[4].innovation.setConstant(std::numeric_limits<double>::quiet_NaN());
  r.innovations[4].whitened_innovation.setConstant(std::numeric_limits<double>::quiet_NaN());
  return r;
}

}  // namespace camnet::testing
