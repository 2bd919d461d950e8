// `camnet map`, `eval` and `compare` end to end on a small simulated dataset, as a user runs
// them: the files they promise exist and parse, the metrics agree with the printed table's
// story (the smoother beats the filter's trajectory without jumps), and mistakes fail with a
// message naming what is wrong.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "camnet/io/dataset.h"
#include "camnet/io/g2o.h"
#include "cli_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using testing::RunCamnet;

// A fresh folder with a simulated dataset per test: ctest runs the tests of this file as
// parallel processes, so they must not share one.
const fs::path& Workspace() {
  static const fs::path dir = [] {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path d =
        fs::path(::testing::TempDir()) /
        (std::string("camnet_cli_mapping_") + test->test_suite_name() + "_" + test->name());
    fs::remove_all(d);
    fs::create_directories(d);
    const auto r = RunCamnet("simulate --scenario tests/pipeline/small_loop.yaml --seed 3 --out '" +
                             (d / "data").string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
  }();
  return dir;
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

// The noise overrides of `simulate` land in the dataset (its noise model and pixel sigma).
TEST(CamnetSimulate, NoiseOverridesLandInTheDataset) {
  const fs::path dir = fs::path(::testing::TempDir()) / "camnet_cli_simulate_noise";
  fs::remove_all(dir);
  const auto r = RunCamnet(
      "simulate -q --scenario tests/pipeline/small_loop.yaml --odometry-noise-scale 4 "
      "--pixel-sigma 0.05 --out '" +
      (dir / "data").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(RunCamnet("simulate -q --scenario tests/pipeline/small_loop.yaml --out '" +
                      (dir / "plain").string() + "'")
                .exit_code,
            0);
  const Dataset scaled = ReadDataset(dir / "data");
  const Dataset plain = ReadDataset(dir / "plain");
  EXPECT_DOUBLE_EQ(scaled.pixel_sigma, 0.05);
  EXPECT_DOUBLE_EQ(scaled.odometry_noise.k_d, 4 * plain.odometry_noise.k_d);
  EXPECT_DOUBLE_EQ(scaled.odometry_noise.k_r, 4 * plain.odometry_noise.k_r);
  EXPECT_DOUBLE_EQ(scaled.odometry_noise.k_drift, 4 * plain.odometry_noise.k_drift);
  EXPECT_NE(RunCamnet("simulate -q --scenario tests/pipeline/small_loop.yaml "
                      "--odometry-noise-scale -1 --out '" +
                      (dir / "bad").string() + "'")
                .exit_code,
            0);
}

TEST(CamnetMap, BothBackendsWriteResultsAndTheirGraph) {
  const fs::path out = Workspace() / "map";
  const auto r = RunCamnet("map -q --backend both --dataset '" + (Workspace() / "data").string() +
                           "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("backend ekf: 3 camera(s) mapped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("backend smoother: 3 camera(s)"), std::string::npos) << r.output;
  for (const char* backend : {"ekf", "smoother"}) {
    for (const char* file :
         {"trajectory.tum", "cameras.yaml", "graph.g2o", "intrinsics/cam0.yaml"}) {
      EXPECT_TRUE(fs::exists(out / backend / file)) << backend << "/" << file;
    }
    const PoseGraph graph = ReadG2o(out / backend / "graph.g2o");
    ASSERT_TRUE(std::holds_alternative<PoseGraph3d>(graph));
    // Robot poses plus the three cameras.
    EXPECT_GT(std::get<PoseGraph3d>(graph).poses.size(), 3u);

    const auto e = RunCamnet("eval --dataset '" + (Workspace() / "data").string() +
                             "' --results '" + (out / backend).string() + "'");
    ASSERT_EQ(e.exit_code, 0) << e.output;
    const nlohmann::json m = ReadJson(out / backend / "metrics.json");
    EXPECT_TRUE(m.dump().find("robot_ate_m") != std::string::npos) << m.dump();
  }
}

TEST(CamnetCompare, MetricsHoldEveryFieldForBothBackends) {
  const fs::path out = Workspace() / "compare";
  const auto r = RunCamnet("compare --quiet --dataset '" + (Workspace() / "data").string() +
                           "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("robot max jump"), std::string::npos) << r.output;
  const nlohmann::json m = ReadJson(out / "metrics.json");
  for (const char* backend : {"ekf", "smoother"}) {
    for (const char* key :
         {"camera_position_rmse_m", "camera_orientation_rmse_deg", "robot_ate_m",
          "robot_max_jump_m", "camera_nees_mean", "camera_nees_floor_mean", "robot_final_nees",
          "run_time_s", "robot_ate_aligned_m", "camera_position_rmse_aligned_m"}) {
      ASSERT_TRUE(m[backend].contains(key)) << backend << "." << key;
      EXPECT_TRUE(m[backend][key].is_number()) << backend << "." << key;
    }
  }
  EXPECT_TRUE(m["smoother"]["uses_calibration_images"].get<bool>());
  // The smoother's trajectory has no filter-style corrections (docs/filter_vs_smoother.md).
  EXPECT_LT(m["smoother"]["robot_max_jump_m"].get<double>(), 0.05);
  EXPECT_LT(m["smoother"]["robot_max_jump_m"].get<double>(),
            0.5 * m["ekf"]["robot_max_jump_m"].get<double>());
  EXPECT_TRUE(fs::exists(out / "ekf" / "trajectory.tum"));
  EXPECT_TRUE(fs::exists(out / "smoother" / "graph.g2o"));
}

TEST(CamnetMap, MistakesFailWithAMessage) {
  const std::string data = (Workspace() / "data").string();
  auto r = RunCamnet("map -q --backend kalman --dataset '" + data + "' --out '" +
                     (Workspace() / "bad").string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("unknown backend 'kalman'"), std::string::npos) << r.output;

  const fs::path config = Workspace() / "bad_smoother.yaml";
  std::ofstream(config) << "smoother:\n  linear_solver: qr\n";
  r = RunCamnet("map -q --backend smoother --dataset '" + data + "' --out '" +
                (Workspace() / "bad").string() + "' --config '" + config.string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("bad_smoother.yaml:2:18"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Workspace() / "bad" / "trajectory.tum"));
}

TEST(CamnetCompare, ADatasetWithoutGroundTruthIsRefused) {
  const fs::path copy = Workspace() / "no_truth";
  fs::remove_all(copy);
  fs::copy(Workspace() / "data", copy, fs::copy_options::recursive);
  fs::remove_all(copy / "groundtruth");
  // dataset.yaml lists its contents; drop the ground-truth entry so the folder stays valid.
  std::ifstream in(copy / "dataset.yaml");
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.find("groundtruth:") == std::string::npos) text += line + "\n";
  }
  in.close();
  std::ofstream(copy / "dataset.yaml") << text;
  const auto r = RunCamnet("compare --quiet --dataset '" + copy.string() + "' --out '" +
                           (Workspace() / "no_truth_out").string() + "'");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("has no ground truth"), std::string::npos) << r.output;
}

// `camnet crlb`: the bound of the small loop's problem, in both files, with the blocks the
// docs quote; a dataset without ground truth is refused.
TEST(CamnetCrlb, WritesTheBoundOfASimulatedRun) {
  const fs::path out = Workspace() / "crlb";
  const auto r = RunCamnet("crlb --dataset '" + (Workspace() / "data").string() + "' --out '" +
                           out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("RMS at the truth"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "crlb.yaml"));
  const nlohmann::json j = ReadJson(out / "crlb.json");
  EXPECT_EQ(j["format"].get<std::string>(), "camnet-crlb");
  ASSERT_EQ(j["cameras"].size(), 3u);
  for (const nlohmann::json& c : j["cameras"]) {
    EXPECT_EQ(c["pose_covariance"].size(), 6u);
    EXPECT_EQ(c["pose_covariance_floor_chart"].size(), 6u);
    EXPECT_EQ(c["intrinsics_covariance"].size(), 9u);
    EXPECT_EQ(c["intrinsics_estimated"].size(), 8u);  // k3 held, as the smoother holds it
    ASSERT_EQ(c["position_aligned_std_m"].size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_GT(c["position_std_m"][i].get<double>(), 0.0);
  }
  // One robot bound per odometry record, the first pose holding the world frame.
  const Dataset dataset = ReadDataset(Workspace() / "data");
  ASSERT_EQ(j["trajectory"].size(), dataset.odometry.size());
  EXPECT_EQ(j["trajectory"][0]["std"][0].get<double>(), 0.0);
  EXPECT_GT(j["trajectory"].back()["std"][0].get<double>(), 0.0);
}

TEST(CamnetCrlb, ADatasetWithoutGroundTruthIsRefused) {
  const fs::path copy = Workspace() / "no_truth_crlb";
  fs::remove_all(copy);
  fs::copy(Workspace() / "data", copy, fs::copy_options::recursive);
  fs::remove_all(copy / "groundtruth");
  std::ifstream in(copy / "dataset.yaml");
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.find("groundtruth:") == std::string::npos) text += line + "\n";
  }
  in.close();
  std::ofstream(copy / "dataset.yaml") << text;
  const auto r = RunCamnet("crlb --dataset '" + copy.string() + "' --out '" +
                           (Workspace() / "no_truth_crlb_out").string() + "'");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("has no ground truth"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace camnet

namespace camnet {
namespace {

// The two studies on a small scenario, one seed each: they run, print their tables and write
// --truth-intrinsics: both back-ends get the simulator's camera models, and the smoother holds
// them, so the intrinsics errors against the truth are zero.
TEST(CamnetExperiment, TruthIntrinsicsHoldsTheCamerasAtTheSimulatorsModels) {
  const fs::path dir = fs::path(::testing::TempDir()) / "camnet_cli_experiment_truth_k";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto r = RunCamnet(
      "experiment compare --scenario tests/pipeline/small_loop.yaml --seeds 1 --truth-intrinsics "
      "--out '" +
      (dir / "compare.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("intrinsics held at the truth"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(dir / "compare.json");
  EXPECT_TRUE(j["truth_intrinsics"].get<bool>());
  for (const char* backend : {"ekf", "smoother"}) {
    EXPECT_EQ(j[backend]["focal_rmse_px"].get<double>(), 0.0) << backend;
    EXPECT_EQ(j[backend]["principal_point_rmse_px"].get<double>(), 0.0) << backend;
    EXPECT_TRUE(j[backend]["camera_nees_floor_average"].is_number()) << backend;
  }
}

// --crlb: each back-end's efficiency against the bound, pooled and per seed; --ekf-jacobians
// truth runs the ideal EKF and says so.
TEST(CamnetExperiment, CrlbReportsTheEfficiencyOfBothBackends) {
  const fs::path dir = fs::path(::testing::TempDir()) / "camnet_cli_experiment_crlb";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto r = RunCamnet(
      "experiment compare --scenario tests/pipeline/small_loop.yaml --seeds 1 --crlb "
      "--ekf-jacobians truth --out '" +
      (dir / "compare.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("efficiency (bound / mean squared error"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(dir / "compare.json");
  EXPECT_EQ(j["ekf_jacobians"].get<std::string>(), "truth");
  for (const char* backend : {"ekf", "smoother"}) {
    const nlohmann::json& pooled = j["crlb"][backend]["pooled"];
    for (const char* part : {"position", "position_aligned", "orientation"}) {
      EXPECT_GT(pooled[part]["efficiency"].get<double>(), 0.0) << backend << " " << part;
      EXPECT_EQ(pooled[part]["samples"].get<int>(), 3) << backend << " " << part;
    }
    EXPECT_EQ(j["crlb"][backend]["cameras"].size(), 3u);
    EXPECT_TRUE(j["per_seed"][0][backend]["crlb"]["position"]["mean_bound"].is_number());
  }
  const auto bad = RunCamnet(
      "experiment compare --scenario tests/pipeline/small_loop.yaml --seeds 1 --ekf-jacobians "
      "oracle");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--ekf-jacobians"), std::string::npos) << bad.output;
}

// JSON with the fields the docs quote.
TEST(CamnetExperiment, CompareAndNeesWriteTheirSummaries) {
  const fs::path dir = fs::path(::testing::TempDir()) / "camnet_cli_experiment";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto r = RunCamnet(
      "experiment compare --scenario tests/pipeline/small_loop.yaml --seeds 2 "
      "--threads 2 --check-optimum --pixel-sigma 0.25 --out '" +
      (dir / "compare.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("camera NEES smoother"), std::string::npos) << r.output;
  nlohmann::json j = ReadJson(dir / "compare.json");
  EXPECT_EQ(j["seeds"].get<int>(), 2);
  for (const char* key : {"robot_ate_m", "robot_max_jump_m", "camera_position_rmse_m"}) {
    EXPECT_TRUE(j["ekf"][key].is_number()) << key;
    EXPECT_TRUE(j["smoother"][key].is_number()) << key;
  }
  EXPECT_EQ(j["smoother"]["camera_nees_samples"].get<int>(), 6);  // 2 seeds x 3 cameras
  EXPECT_DOUBLE_EQ(j["pixel_sigma"].get<double>(), 0.25);
  for (const char* part : {"xy", "z", "tilt", "yaw", "floor_xy"}) {
    EXPECT_TRUE(j["smoother"]["camera_nees_parts"][part].is_number()) << part;
  }
  // Every seed's answer is at the optimum of a solve from the truth (this loop is easy), and
  // the per-seed rows say which start gave it.
  EXPECT_EQ(j["optimum_check"]["seeds_above_truth_start"].get<int>(), 0) << r.output;
  ASSERT_EQ(j["per_seed"].size(), 2u);
  EXPECT_TRUE(j["per_seed"][0]["smoother"]["start"].is_string());
  EXPECT_TRUE(j["per_seed"][0]["smoother"]["truth_start_cost"].is_number());
  // Each seed's cameras at once: 2 seeds x 3 cameras x 6 dof, the sum of the per-seed rows.
  const nlohmann::json& joint = j["smoother"]["camera_joint_nees"];
  EXPECT_EQ(joint["dof"].get<int>(), 36);
  EXPECT_NEAR(joint["per_dof"].get<double>() * 36,
              j["per_seed"][0]["smoother"]["camera_joint_nees"].get<double>() +
                  j["per_seed"][1]["smoother"]["camera_joint_nees"].get<double>(),
              1e-9);
  EXPECT_TRUE(j["ekf"]["camera_joint_nees"]["per_dof"].is_number());
  // The same three tests in the floor chart, built the same way from the per-seed rows.
  const nlohmann::json& joint_floor = j["smoother"]["camera_joint_nees_floor"];
  EXPECT_EQ(joint_floor["dof"].get<int>(), 36);
  EXPECT_NEAR(joint_floor["per_dof"].get<double>() * 36,
              j["per_seed"][0]["smoother"]["camera_joint_nees_floor"].get<double>() +
                  j["per_seed"][1]["smoother"]["camera_joint_nees_floor"].get<double>(),
              1e-9);
  EXPECT_NEAR(j["smoother"]["camera_nees_floor_per_seed"]["mean"].get<double>(),
              0.5 * (j["per_seed"][0]["smoother"]["camera_nees_floor_mean"].get<double>() +
                     j["per_seed"][1]["smoother"]["camera_nees_floor_mean"].get<double>()),
              1e-9);
  EXPECT_EQ(j["smoother"]["camera_nees_floor_samples"].get<int>(), 6);
  // The per-seed interval is built on the per-seed rows' averages.
  const nlohmann::json& seed = j["smoother"]["camera_nees_per_seed"];
  EXPECT_EQ(seed["seeds"].get<int>(), 2);
  const double a = j["per_seed"][0]["smoother"]["camera_nees_mean"].get<double>();
  const double b = j["per_seed"][1]["smoother"]["camera_nees_mean"].get<double>();
  EXPECT_NEAR(seed["mean"].get<double>(), 0.5 * (a + b), 1e-9);
  EXPECT_NEAR(seed["median"].get<double>(), 0.5 * (a + b), 1e-9);
  // Two values: t_0.975(1) = 12.706 times |a - b| / 2.
  EXPECT_NEAR(seed["interval"][1].get<double>() - seed["mean"].get<double>(),
              12.706 * std::abs(a - b) / 2.0, 1e-3 * std::abs(a - b) + 1e-9);

  r = RunCamnet("experiment nees --scenario tests/pipeline/small_loop.yaml --seeds 2 --out '" +
                (dir / "nees.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = ReadJson(dir / "nees.json");
  EXPECT_EQ(j["cameras_pooled"]["runs"].get<int>(), 6);
  EXPECT_TRUE(j["robot_final"]["average_nees"].is_number());

  // The ideal EKF with its linearity probe: one CSV row per update, and the probe's NEES of the
  // actual error (state coordinates) matching the study's (box-plus tangent) to first order.
  r = RunCamnet(
      "experiment nees --scenario tests/pipeline/small_loop.yaml --seeds 2 "
      "--ekf-jacobians truth --linearity-csv '" +
      (dir / "lin.csv").string() + "' --out '" + (dir / "lin.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = ReadJson(dir / "lin.json");
  const nlohmann::json& lin = j["linearity"];
  EXPECT_EQ(lin["cameras_pooled"]["nees"]["runs"].get<int>(), 6);
  EXPECT_NEAR(lin["cameras_pooled"]["nees"]["average_nees"].get<double>(),
              j["cameras_pooled"]["average_nees"].get<double>(),
              0.02 * j["cameras_pooled"]["average_nees"].get<double>());
  EXPECT_EQ(lin["all_updates"]["updates"].get<int>(), j["observations"].get<int>());
  std::ifstream csv(dir / "lin.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, j["observations"].get<int>());

  r = RunCamnet("experiment compare --scenario tests/pipeline/small_loop.yaml --seeds 0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--seeds"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace camnet
