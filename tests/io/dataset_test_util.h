#pragma once
// A synthetic dataset with every part filled (random values from a seeded
// generator, chosen to stress the number formatting), and file helpers for the
// dataset tests.

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "camnet/io/dataset.h"

namespace camnet::testing {

inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("camnet_dataset_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

inline Dataset MakeSyntheticDataset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // Magnitudes from 1e-12 to 1e3, so short and 17-digit decimals both occur.
  auto number = [&] { return unit(rng) * std::pow(10.0, std::floor(unit(rng) * 7.5 - 4.5)); };
  auto angle = [&] { return WrapAngle(unit(rng) * std::numbers::pi); };

  Dataset d;
  d.name = "synthetic \"test\": #1";
  d.target_config = std::filesystem::path(CAMNET_SOURCE_DIR) / "config" / "target_paper.yaml";
  d.initial_pose = Pose2{number(), number(), angle()};
  d.odometry_noise = OdometryNoise{1.0e-4 * (1 + unit(rng)), 0.1, 3.05e-4};
  d.pixel_sigma = 0.3;
  d.cameras = {0, 3, 7};
  std::int64_t t_ns = 1'000'000'000;
  for (int i = 0; i < 50; ++i) {
    t_ns += 1 + static_cast<std::int64_t>((unit(rng) + 1.0) * 3e8);
    d.odometry.push_back({t_ns, Pose2{number(), number(), angle()}});
  }
  d.odometry[3].increment = Pose2{0.1, -0.0, 0.0};  // exact decimals and a negative zero
  d.images[0] = {{1'500'000'000, "1500000000.png"}, {2'000'000'001, "2000000001.png"}};
  d.images[7] = {{3'000'000'000, "3000000000.png"}};
  std::vector<ImageObservation> detections;
  for (int i = 0; i < 12; ++i) {
    ImageObservation obs;
    obs.cam = d.cameras[i % 3];
    obs.t_ns = 1'000'000'000 + 100'000'000 * (i / 2);
    for (int k = 0; k < 1 + i % 4; ++k) {
      TagObservation tag;
      tag.tag_id = (i * 7 + k * 5) % 54;
      for (auto& c : tag.corners) c = Eigen::Vector2d(320 + 300 * unit(rng), 240 + 200 * unit(rng));
      obs.tags.push_back(tag);
    }
    detections.push_back(obs);
  }
  d.detections = detections;
  GroundTruth gt;
  for (const OdometryRecord& r : d.odometry)
    gt.robot.push_back({r.t_ns, Pose2{number(), number(), angle()}});
  for (int cam : d.cameras) {
    CameraTruth c;
    c.cam = cam;
    c.T_world_cam.linear() =
        Eigen::AngleAxisd(angle(), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized())
            .toRotationMatrix();
    c.T_world_cam.translation() = Eigen::Vector3d(number(), number(), 2.2);
    c.camera.width = 640;
    c.camera.height = 480;
    c.camera.params << 790 + unit(rng), 791 + unit(rng), 320 + unit(rng), 240 + unit(rng),
        0.01 * unit(rng), 0.001 * unit(rng), 1e-4 * unit(rng), 1e-4 * unit(rng), 0.0;
    gt.cameras.push_back(c);
  }
  d.groundtruth = gt;
  d.calibration = {{0, "rotation", 1'000'000'000, 1'200'000'000},
                   {7, "square", 1'300'000'000, 1'300'000'000}};
  return d;
}

// Writes the dataset plus empty image files so the reader finds them.
inline void WriteWithImages(const std::filesystem::path& dir, const Dataset& d) {
  WriteDataset(dir, d);
  for (const auto& [cam, records] : d.images) {
    for (const ImageRecord& r : records) {
      WriteText(dir / ("cam" + std::to_string(cam)) / "data" / r.file, "");
    }
  }
}

}  // namespace camnet::testing
