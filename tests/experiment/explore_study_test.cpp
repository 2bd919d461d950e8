// The exploration study (camnet/experiment/explore_study.h): its shards joined give the bytes
// of the study run in one process, the merge refuses shards that do not make one study, and
// the summary's statistics are those of the runs.

#include "camnet/experiment/explore_study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "camnet/config/config_error.h"
#include "test_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

ExploreStudyOptions SmallStudy() {
  ExploreStudyOptions o;
  o.world_class = "delaunay";
  o.sizes = {4, 5};
  o.seeds = 2;
  o.strategies = {"depth", "nearest"};
  o.backends = {Backend::kEkf};
  o.threads = 2;
  o.source_dir = testing::SourceDir();
  return o;
}

const std::vector<ExploreStudyRun>& WholeStudy() {
  static const std::vector<ExploreStudyRun> runs = RunExploreStudy(SmallStudy()).runs;
  return runs;
}

// RunExploration, except that the run of seed 2 with Return-to-Nearest throws.
ExploreOutcome FailingNearestOfSeedTwo(const ExplorationWorld& world, const ExploreOptions& o,
                                       std::uint64_t seed) {
  if (seed == 2 && o.strategy == "nearest") throw std::runtime_error("injected failure");
  return RunExploration(world, o, seed);
}

fs::path Write(const std::string& name, const std::string& text) {
  const fs::path file = fs::path(::testing::TempDir()) / name;
  std::ofstream(file) << text;
  return file;
}

ExploreStudyFile Shard(int index, int count, const std::string& name,
                       const ExploreFunction& explore = {}) {
  ExploreStudyOptions o = SmallStudy();
  o.shard_index = index;
  o.shard_count = count;
  return ReadExploreStudy(Write(name, ExploreStudyJson(o, RunExploreStudy(o, {}, explore), false)));
}

TEST(ExploreStudy, EveryJobOnceInProcessOrder) {
  const std::vector<ExploreStudyRun>& runs = WholeStudy();
  ASSERT_EQ(runs.size(), 2u * 2u * 2u);  // sizes x seeds x strategies
  EXPECT_EQ(runs[0].size, 4);
  EXPECT_EQ(runs[0].seed, 1);
  EXPECT_EQ(runs[0].strategy, "depth");
  EXPECT_EQ(runs[1].strategy, "nearest");
  EXPECT_EQ(runs.back().size, 5);
  EXPECT_EQ(runs.back().seed, 2);
  for (const ExploreStudyRun& r : runs) {
    EXPECT_EQ(r.cameras_total, r.size);
    EXPECT_EQ(r.scores.at("ekf").cameras_mapped, r.size) << r.size << " " << r.seed;
    EXPECT_GT(r.distance_m, 0.0);
  }
}

TEST(ExploreStudy, ShardsMergedAreTheStudyRunInOneProcess) {
  const std::string whole = ExploreStudyJson(SmallStudy(), {WholeStudy(), {}}, false);
  const ExploreStudyFile merged = MergeExploreStudyShards(
      {Shard(1, 3, "s1.json"), Shard(0, 3, "s0.json"), Shard(2, 3, "s2.json")});
  EXPECT_EQ(ExploreStudyJson(merged.options, merged.result, false), whole);
}

TEST(ExploreStudy, TheMergeRefusesWhatIsNotOneStudy) {
  const ExploreStudyFile s0 = Shard(0, 2, "m0.json");
  const ExploreStudyFile s1 = Shard(1, 2, "m1.json");
  EXPECT_THROW(MergeExploreStudyShards({s0}), std::invalid_argument);      // shard 1/2 missing
  EXPECT_THROW(MergeExploreStudyShards({s0, s0}), std::invalid_argument);  // twice
  ExploreStudyFile other = s1;
  other.options.seeds = 3;  // another study's shard
  EXPECT_THROW(MergeExploreStudyShards({s0, other}), std::invalid_argument);
  ExploreStudyFile moved = s1;
  moved.result.runs.push_back(s0.result.runs.front());  // a run of shard 0 in shard 1
  EXPECT_THROW(MergeExploreStudyShards({s0, moved}), std::invalid_argument);
  ExploreStudyFile cut = s1;
  cut.result.runs.pop_back();
  EXPECT_THROW(MergeExploreStudyShards({s0, cut}), std::invalid_argument);
  ExploreStudyFile seen = s1;
  seen.options.sightings = Sightings::kStops;  // the same worlds, seen only at the stops
  EXPECT_THROW(MergeExploreStudyShards({s0, seen}), std::invalid_argument);
  EXPECT_NO_THROW(MergeExploreStudyShards({s1, s0}));
}

TEST(ExploreStudy, AFailingRunIsRecordedAndLosesNoOtherRun) {
  const ExploreStudyResult result = RunExploreStudy(SmallStudy(), {}, FailingNearestOfSeedTwo);
  // Sizes 4 and 5, seed 2, nearest: two failures in job order; the six other runs are the
  // whole study's, unchanged.
  ASSERT_EQ(result.failures.size(), 2u);
  for (const ExploreStudyFailure& f : result.failures) {
    EXPECT_EQ(f.seed, 2);
    EXPECT_EQ(f.strategy, "nearest");
    EXPECT_EQ(f.error, "injected failure");
  }
  EXPECT_EQ(result.failures[0].size, 4);
  EXPECT_EQ(result.failures[1].size, 5);
  std::vector<ExploreStudyRun> expected;
  for (const ExploreStudyRun& r : WholeStudy()) {
    if (!(r.seed == 2 && r.strategy == "nearest")) expected.push_back(r);
  }
  EXPECT_EQ(ExploreStudyJson(SmallStudy(), {result.runs, {}}, false),
            ExploreStudyJson(SmallStudy(), {expected, {}}, false));
  // Written and read back, and its shards merged, it is the same study.
  const std::string bytes = ExploreStudyJson(SmallStudy(), result, false);
  const ExploreStudyFile read = ReadExploreStudy(Write("failed.json", bytes));
  ASSERT_EQ(read.result.failures.size(), 2u);
  EXPECT_EQ(read.result.failures[1].error, "injected failure");
  EXPECT_EQ(ExploreStudyJson(read.options, read.result, false), bytes);
  const ExploreStudyFile s0 = Shard(0, 2, "f0.json", FailingNearestOfSeedTwo);
  const ExploreStudyFile s1 = Shard(1, 2, "f1.json", FailingNearestOfSeedTwo);
  const ExploreStudyFile merged = MergeExploreStudyShards({s1, s0});
  EXPECT_EQ(ExploreStudyJson(merged.options, merged.result, false), bytes);
  // A failed run counts as one of the study's: without it the shards are not the whole study.
  ExploreStudyFile lost = s1;  // jobs 1 and 3 (seed 2) are shard 1's
  ASSERT_EQ(lost.result.failures.size(), 2u);
  lost.result.failures.pop_back();
  EXPECT_THROW(MergeExploreStudyShards({s0, lost}), std::invalid_argument);
}

// A strategy that reads the belief runs once per back-end: both runs of a world are the
// study's, in the merge too.
TEST(ExploreStudy, TheMergeKeepsTheRunOfEachDrivingBackEnd) {
  ExploreStudyOptions o = SmallStudy();
  o.sizes = {4};
  o.strategies = {"adaptive"};
  o.backends = {Backend::kEkf, Backend::kSmoother};
  const std::string whole = ExploreStudyJson(o, RunExploreStudy(o), false);
  std::vector<ExploreStudyFile> shards;
  for (int i = 0; i < 2; ++i) {
    ExploreStudyOptions s = o;
    s.shard_index = i;
    s.shard_count = 2;
    shards.push_back(ReadExploreStudy(Write("both" + std::to_string(i) + ".json",
                                            ExploreStudyJson(s, RunExploreStudy(s), false))));
  }
  ASSERT_EQ(shards[0].result.runs.size(), 2u);  // seed 1, driven by each back-end
  EXPECT_EQ(shards[0].result.runs[0].driven_by, "ekf");
  EXPECT_EQ(shards[0].result.runs[1].driven_by, "smoother");
  const ExploreStudyFile merged = MergeExploreStudyShards(shards);
  EXPECT_EQ(ExploreStudyJson(merged.options, merged.result, false), whole);
}

TEST(ExploreStudy, AWorldThatCannotBeBuiltFailsEachOfItsRuns) {
  ExploreStudyOptions o = SmallStudy();
  o.sizes = {4};
  o.seeds = 1;
  o.source_dir = fs::path(::testing::TempDir()) / "no_checkout";  // no config/target_paper.yaml
  const ExploreStudyResult result = RunExploreStudy(o);
  EXPECT_TRUE(result.runs.empty());
  ASSERT_EQ(result.failures.size(), 2u);  // depth and nearest
  EXPECT_EQ(result.failures[0].strategy, "depth");
  EXPECT_EQ(result.failures[1].strategy, "nearest");
  EXPECT_NE(result.failures[0].error.find("the world: "), std::string::npos)
      << result.failures[0].error;
  EXPECT_NE(result.failures[0].error.find("target_paper.yaml"), std::string::npos)
      << result.failures[0].error;
}

TEST(ExploreStudy, SightingsAtStopsAreRecordedAndOnlyForThePapersStrategies) {
  ExploreStudyOptions o = SmallStudy();
  o.sizes = {4};
  o.seeds = 1;
  o.sightings = Sightings::kStops;
  const ExploreStudyFile read =
      ReadExploreStudy(Write("stops.json", ExploreStudyJson(o, RunExploreStudy(o), false)));
  EXPECT_EQ(read.options.sightings, Sightings::kStops);
  EXPECT_EQ(Shard(0, 2, "all.json").options.sightings, Sightings::kAll);
  o.strategies = {"nearest", "adaptive"};
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(ExploreStudy, ReadingAFileThatIsNoStudyNamesIt) {
  const fs::path file = Write("not_a_study.json", "{\"format\": \"camnet-results\"}\n");
  try {
    ReadExploreStudy(file);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadExploreStudy(Write("cut.json", "{\"format\": \"camnet-explore-study\", ")),
               ConfigError);
}

TEST(ExploreStudy, TheSummaryIsTheRunsStatistics) {
  const std::vector<ExploreStudyRun>& runs = WholeStudy();
  const ExploreStudySummary s = SummarizeExploreStudy(runs);
  ASSERT_EQ(s.cells.size(), 4u);  // 2 sizes x 2 strategies x 1 back-end
  for (const ExploreCell& c : s.cells) {
    double distance = 0.0, lo = 1e300, hi = -1e300;
    int n = 0;
    for (const ExploreStudyRun& r : runs) {
      if (r.size != c.size || r.strategy != c.strategy) continue;
      distance += r.distance_m;
      lo = std::min(lo, r.scores.at("ekf").camera_error_mean_m);
      hi = std::max(hi, r.scores.at("ekf").camera_error_mean_m);
      ++n;
    }
    EXPECT_EQ(c.runs, n);
    EXPECT_NEAR(c.distance.mean, distance / n, 1e-9);
    EXPECT_EQ(c.error_min_m, lo);
    EXPECT_EQ(c.error_max_m, hi);
  }
}

// The error growth's slope is the least-squares slope: on runs whose error is exactly linear in
// the size it is that line with a zero-width interval.
TEST(ExploreStudy, ErrorGrowthIsTheLeastSquaresSlope) {
  std::vector<ExploreStudyRun> runs;
  for (int size : {10, 20, 30, 40}) {
    for (int seed = 1; seed <= 2; ++seed) {
      ExploreStudyRun r;
      r.world_class = "delaunay";
      r.size = size;
      r.seed = seed;
      r.strategy = "depth";
      r.scores["ekf"].camera_error_origin_mean_m = 0.05 + 0.002 * size;
      runs.push_back(r);
    }
  }
  const ExploreStudySummary s = SummarizeExploreStudy(runs);
  ASSERT_EQ(s.growth.size(), 1u);
  EXPECT_NEAR(s.growth[0].slope_m_per_node, 0.002, 1e-12);
  EXPECT_NEAR(s.growth[0].intercept_m, 0.05, 1e-12);
  EXPECT_NEAR(s.growth[0].slope_upper - s.growth[0].slope_lower, 0.0, 1e-9);
  runs[0].scores["ekf"].camera_error_origin_mean_m += 0.01;  // noise widens the interval
  const ExploreStudySummary noisy = SummarizeExploreStudy(runs);
  EXPECT_LT(noisy.growth[0].slope_lower, noisy.growth[0].slope_m_per_node);
  EXPECT_GT(noisy.growth[0].slope_upper, noisy.growth[0].slope_m_per_node);
}

}  // namespace
}  // namespace camnet
