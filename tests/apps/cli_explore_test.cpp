// `camnet explore` and `camnet experiment explore` as a user runs them: the results folder
// `camnet map` writes plus explore.json, scored by `camnet eval` against the run's truth; the
// same seed gives the same bytes; shards run apart and merged give the study run at once.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include "camnet/io/results.h"
#include "cli_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using testing::ReadBytes;
using testing::RunCamnet;

std::string Cat(std::initializer_list<std::string> pieces) {
  std::string out;
  for (const std::string& p : pieces) out += p;
  return out;
}

std::string QuotedPath(const fs::path& p) { return Cat({"'", p.string(), "'"}); }

fs::path ExploreWorkspace() {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(::testing::TempDir()) / Cat({"camnet_cli_explore_", test->name()});
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json ReadJsonFile(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// The JSON without its timing fields (wall-clock time differs between runs).
nlohmann::json WithoutTiming(nlohmann::json j) {
  for (const char* key :
       {"planner_seconds_per_decision_mean", "planner_seconds_per_decision_max", "run_time_s",
        "planner_seconds_mean", "planner_seconds_max", "run_seconds", "planner_s"}) {
    if (j.is_object()) j.erase(key);
  }
  for (auto& [key, value] : j.items()) {
    if (value.is_structured()) value = WithoutTiming(value);
  }
  return j;
}

std::string GraphWorld(const fs::path& dir) {
  const fs::path file = dir / "graph6.yaml";
  std::ofstream(file) << "name: graph6\nseed: 4\ntarget: " << CAMNET_SOURCE_DIR
                      << "/config/target_paper.yaml\nworld: {type: random_graph, graph: delaunay,"
                         " nodes: 6, extent: [20, 20], min_spacing: 6, seed: 4}\n";
  return QuotedPath(file);
}

TEST(CamnetExplore, WritesTheMapsResultsFolderAndExploreJson) {
  const fs::path d = ExploreWorkspace();
  const std::string world = GraphWorld(d);
  for (const char* backend : {"ekf", "smoother"}) {
    const fs::path out = d / backend;
    const auto r = RunCamnet(Cat({"explore -q --world ", world, " --strategy nearest --backend ",
                                  backend, " --seed 3 --out ", QuotedPath(out)}));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json j = ReadJsonFile(out / "explore.json");
    EXPECT_EQ(j.at("cameras_mapped").get<int>(), 6) << backend;
    EXPECT_EQ(j.at("backend"), backend);
    for (const char* key :
         {"distance_m", "camera_sigma3_area_m2_mean", "camera_position_rmse_m",
          "camera_position_rmse_aligned_m", "decisions", "planner_seconds_per_decision_mean"}) {
      EXPECT_TRUE(j.at(key).is_number()) << key;
    }
    EXPECT_GT(j.at("distance_m").get<double>(), 0.0);
    const MappingResults results = ReadMappingResults(out);
    EXPECT_EQ(results.estimate.cameras.size(), 6u);
    // The run's own truth scores the folder as `camnet map`'s would be.
    const auto e = RunCamnet(
        Cat({"eval --dataset ", QuotedPath(out / "dataset"), " --results ", QuotedPath(out)}));
    EXPECT_EQ(e.exit_code, 0) << e.output;
  }
}

TEST(CamnetExplore, TheSameSeedGivesTheSameBytes) {
  const fs::path d = ExploreWorkspace();
  const std::string world = GraphWorld(d);
  for (const char* run : {"a", "b"}) {
    ASSERT_EQ(RunCamnet(Cat({"explore -q --world ", world, " --strategy depth --seed 5 --out ",
                             QuotedPath(d / run)}))
                  .exit_code,
              0);
  }
  EXPECT_EQ(WithoutTiming(ReadJsonFile(d / "a" / "explore.json")),
            WithoutTiming(ReadJsonFile(d / "b" / "explore.json")));
  // Every other file, the dataset with its truth included, byte for byte.
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(d / "a")) {
    const fs::path rel = fs::relative(entry.path(), d / "a");
    if (!entry.is_regular_file() || rel == "explore.json") continue;
    ASSERT_TRUE(fs::is_regular_file(d / "b" / rel)) << rel;
    EXPECT_EQ(ReadBytes(entry.path()), ReadBytes(d / "b" / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 8);
}

TEST(CamnetExplore, MistakesFailWithAMessage) {
  const fs::path d = ExploreWorkspace();
  auto r = RunCamnet(
      Cat({"explore --world ", GraphWorld(d), " --strategy sideways --out ", QuotedPath(d / "x")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("strategy"), std::string::npos) << r.output;
  std::ofstream(d / "bad.yaml") << "name: bad\nworld: {type: random_graph, nodes: -3}\n";
  r = RunCamnet(
      Cat({"explore --world ", QuotedPath(d / "bad.yaml"), " --out ", QuotedPath(d / "y")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "y"));
  // A predicting strategy with the robot seen only at its stops: refused, naming both.
  r = RunCamnet(Cat({"explore --world ", GraphWorld(d),
                     " --strategy adaptive --sightings stops --out ", QuotedPath(d / "z")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("sightings 'stops'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'adaptive'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "z"));
  r = RunCamnet(
      Cat({"explore --world ", GraphWorld(d), " --sightings some --out ", QuotedPath(d / "z")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--sightings"), std::string::npos) << r.output;
  // An output that would replace the world file it reads is refused before anything runs.
  const std::string world = GraphWorld(d);
  const std::string before = ReadBytes(d / "graph6.yaml");
  r = RunCamnet(Cat({"explore --world ", world, " --out ", QuotedPath(d)}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("graph6.yaml"), std::string::npos) << r.output;
  EXPECT_EQ(ReadBytes(d / "graph6.yaml"), before);
}

TEST(CamnetExperimentExplore, ShardsMergedGiveTheWholeStudy) {
  const fs::path d = ExploreWorkspace();
  const std::string study =
      "experiment explore --world-class delaunay --sizes 4,5 --seeds 2 --strategies depth,origin "
      "--threads 1";
  ASSERT_EQ(RunCamnet(Cat({study, " --out ", QuotedPath(d / "all.json")})).exit_code, 0);
  for (const char* shard : {"0", "1"}) {
    const auto r = RunCamnet(
        Cat({study, " --shard ", shard, "/2 --out ", QuotedPath(d / Cat({"s", shard, ".json"}))}));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  auto r = RunCamnet(Cat({"experiment explore-merge --out ", QuotedPath(d / "merged.json"), " ",
                          QuotedPath(d / "s1.json"), " ", QuotedPath(d / "s0.json")}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json all = WithoutTiming(ReadJsonFile(d / "all.json"));
  EXPECT_EQ(all.at("runs").size(), 8u);
  EXPECT_EQ(all, WithoutTiming(ReadJsonFile(d / "merged.json")));
  // One shard alone is not the study; the merge names what is missing and writes nothing.
  r = RunCamnet(Cat({"experiment explore-merge --out ", QuotedPath(d / "half.json"), " ",
                     QuotedPath(d / "s0.json")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "half.json"));
  // The figures script reads the study: Table 2 with a row per strategy, Fig. 10d over the two
  // sizes; a file that is no study is refused by name.
  r = testing::RunInSourceDir(Cat({"/usr/bin/python3 apps/scripts/explore_figures.py --out ",
                                   QuotedPath(d / "figs"), " ", QuotedPath(d / "merged.json")}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream table(d / "figs" / "table2.md");
  std::stringstream rows;
  rows << table.rdbuf();
  for (const char* row : {"| delaunay | 4 | depth | 2 |", "| delaunay | 5 | origin | 2 |"}) {
    EXPECT_NE(rows.str().find(row), std::string::npos) << rows.str();
  }
  EXPECT_TRUE(fs::exists(d / "figs" / "fig10d_delaunay_ekf.png"));
  EXPECT_TRUE(fs::exists(d / "figs" / "fig9_delaunay_ekf.png"));
  r = testing::RunInSourceDir(
      Cat({"/usr/bin/python3 apps/scripts/explore_figures.py --out ", QuotedPath(d / "figs"), " ",
           QuotedPath(d / "s0.json.missing")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("s0.json.missing"), std::string::npos) << r.output;
  // Nor may the merge replace one of its inputs.
  r = RunCamnet(Cat({"experiment explore-merge --out ", QuotedPath(d / "s0.json"), " ",
                     QuotedPath(d / "s0.json"), " ", QuotedPath(d / "s1.json")}));
  EXPECT_NE(r.exit_code, 0);
}

// A run that fails is reported, recorded under "failed_runs" and listed by the figure
// scripts; the study still writes its JSON and exits non-zero. Run outside a checkout, no
// world can be built (config/target_paper.yaml is missing), so every run fails.
TEST(CamnetExperimentExplore, FailedRunsAreRecordedAndTheStudyExitsNonZero) {
  const fs::path d = ExploreWorkspace();
  fs::create_directories(d / "elsewhere");
  auto r = testing::RunInSourceDir(
      Cat({"cd ", QuotedPath(d / "elsewhere"), " && '", testing::CamnetBinary(),
           "' experiment explore --world-class delaunay --sizes 4 --seeds 1 --strategies "
           "depth,adaptive --threads 1 --out ",
           QuotedPath(d / "failed.json")}));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("failed run: delaunay 4, seed 1, adaptive (ekf-driven): the world: "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("error: 2 of 2 runs failed"), std::string::npos) << r.output;
  const nlohmann::json study = ReadJsonFile(d / "failed.json");
  EXPECT_TRUE(study.at("runs").empty());
  ASSERT_EQ(study.at("failed_runs").size(), 2u);
  EXPECT_EQ(study["failed_runs"][0].at("strategy"), "depth");
  EXPECT_EQ(study["failed_runs"][1].at("driven_by"), "ekf");
  EXPECT_NE(study["failed_runs"][1].at("error").get<std::string>().find("target_paper.yaml"),
            std::string::npos);
  for (const char* script : {"explore_figures.py", "adaptive_figures.py"}) {
    r = testing::RunInSourceDir(Cat({"/usr/bin/python3 apps/scripts/", script, " --out ",
                                     QuotedPath(d / "figs"), " ", QuotedPath(d / "failed.json")}));
    ASSERT_EQ(r.exit_code, 0) << script << r.output;
    EXPECT_NE(r.output.find("Failed runs, in no table above (2):"), std::string::npos)
        << script << r.output;
  }
}

// A lambda sweep of the adaptive strategy beside Return-to-Nearest: each adaptive run decides
// on its back-end and carries its forecasts' medians and a verdict field; the script writes the
// table, the forecasts' honesty and the Pareto plot; bad strategy specs are refused.
TEST(CamnetExperimentExplore, AnAdaptiveSweepGivesItsTableAndParetoPlot) {
  const fs::path d = ExploreWorkspace();
  auto r =
      RunCamnet(Cat({"experiment explore --world-class delaunay --sizes 6 --seeds 2 "
                     "--strategies nearest,adaptive@0.2,adaptive@2 --threads 1 --out ",
                     QuotedPath(d / "sweep.json")}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json study = ReadJsonFile(d / "sweep.json");
  int adaptive = 0;
  for (const nlohmann::json& run : study.at("runs")) {
    if (run.at("strategy").get<std::string>().rfind("adaptive", 0) != 0) continue;
    ++adaptive;
    EXPECT_EQ(run.at("driven_by"), "ekf");
    EXPECT_TRUE(run.at("forecast_new_camera_trace_ratio_median").is_number()) << run.dump();
    // The split by the EKF's gate: a count of plans, at most one per decision.
    EXPECT_GE(run.at("forecast_gated_plans").get<int>(), 0) << run.dump();
    EXPECT_LE(run.at("forecast_gated_plans").get<int>(), run.at("decisions").get<int>());
    EXPECT_TRUE(run.contains("forecast_robot_trace_ratio_median_ungated")) << run.dump();
  }
  EXPECT_EQ(adaptive, 4);
  EXPECT_EQ(study.at("options").at("adaptive").at("criterion"), "d");
  EXPECT_EQ(study.at("options").at("adaptive").at("lambda_relative"), false);
  EXPECT_EQ(study.at("options").at("adaptive").at("shared_error_irreducible"), false);
  // Another criterion, relative units and the forecasts' bias are recorded with the study.
  r =
      RunCamnet(Cat({"experiment explore --world-class delaunay --sizes 6 --seeds 1 "
                     "--strategies adaptive@1.6 --criterion m --lambda-units relative "
                     "--forecast-bias irreducible --threads 1 --out ",
                     QuotedPath(d / "m.json")}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = ReadJsonFile(d / "m.json");
  EXPECT_EQ(m.at("options").at("adaptive").at("criterion"), "m");
  EXPECT_EQ(m.at("options").at("adaptive").at("lambda_relative"), true);
  EXPECT_EQ(m.at("options").at("adaptive").at("shared_error_irreducible"), true);
  EXPECT_EQ(m.at("runs").size(), 1u);
  r = testing::RunInSourceDir(Cat({"/usr/bin/python3 apps/scripts/adaptive_figures.py --out ",
                                   QuotedPath(d / "figs"), " ", QuotedPath(d / "sweep.json")}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nearest"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(d / "figs" / "adaptive.md"));
  EXPECT_NE(ReadBytes(d / "figs" / "adaptive.md").find("gated out no detection"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(d / "figs" / "pareto_delaunay_6_ekf.png"));
  for (const char* bad : {"adaptive@x", "nearest@0.1", "greedy"}) {
    r =
        RunCamnet(Cat({"experiment explore --world-class delaunay --sizes 6 --seeds 1 "
                       "--strategies ",
                       bad, " --out ", QuotedPath(d / "bad.json")}));
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "bad.json"));
  }
}

}  // namespace
}  // namespace camnet
