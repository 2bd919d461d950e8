// The bad-input table: every command fed inputs a hostile or careless user might give it. Each
// case must exit non-zero with a message holding the expected fragment, and leave every file of
// the workspace (the dataset, the results, the scenario, the configs) exactly as it was.
//
// Placeholders in a case's command: {W} the workspace, {D} a simulated dataset in it, {R} a
// results folder mapped from {D}, {S} a scenario (small_loop, with its target copied next to
// it), {G} a small g2o file, {T} the scenario's target copy. `files` are written into {W}
// before the table runs (bad configs); they are part of the checked workspace too.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_support.h"
#include "camnet/io/png.h"

namespace camnet::testing {
namespace {

namespace fs = std::filesystem;

struct BadInput {
  std::string command;   // camnet arguments, with placeholders
  std::string expected;  // a fragment of the message, with placeholders
};

std::string Substitute(std::string text, const std::map<std::string, std::string>& values) {
  for (const auto& [key, value] : values) {
    for (std::size_t at = text.find(key); at != std::string::npos;
         at = text.find(key, at + value.size())) {
      text.replace(at, key.size(), value);
    }
  }
  return text;
}

// Every entry under `root` (files with their bytes, folders and links by name): what a failed
// command must leave as it found it.
std::map<std::string, std::string> Snapshot(const fs::path& root) {
  std::map<std::string, std::string> entries;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = fs::relative(it->path(), root).string();
    if (it->is_symlink()) {
      entries[name] = "link -> " + fs::read_symlink(it->path()).string();
      it.disable_recursion_pending();
    } else if (it->is_directory()) {
      entries[name] = "folder";
    } else {
      entries[name] = ReadBytes(it->path());
    }
  }
  return entries;
}

void WriteText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// The workspace of one test (ctest runs the tests of a file as parallel processes).
class BadInputTable : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    w_ = fs::path(::testing::TempDir()) / (std::string("camnet_bad_input_") + test->name());
    fs::remove_all(w_);
    fs::create_directories(w_);
    const fs::path source = CAMNET_SOURCE_DIR;
    fs::copy_file(source / "config/target_paper.yaml", w_ / "target.yaml");
    std::string scenario = ReadBytes(source / "tests/pipeline/small_loop.yaml");
    scenario.replace(scenario.find("../../config/target_paper.yaml"),
                     std::string("../../config/target_paper.yaml").size(), "target.yaml");
    WriteText(w_ / "scenario.yaml", scenario);
    WriteText(w_ / "graph.g2o",
              "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n");
    values_ = {{"{W}", w_.string()},
               {"{D}", (w_ / "data").string()},
               {"{R}", (w_ / "results").string()},
               {"{S}", (w_ / "scenario.yaml").string()},
               {"{T}", (w_ / "target.yaml").string()},
               {"{G}", (w_ / "graph.g2o").string()}};
  }
  void TearDown() override { fs::remove_all(w_); }

  // The dataset (and, with `results`, a results folder mapped from it).
  void MakeDataset(bool results) {
    const CliResult sim =
        RunCamnet(Substitute("simulate -q --scenario {S} --seed 3 --out '{D}'", values_));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    if (!results) return;
    const CliResult map = RunCamnet(Substitute("map -q --dataset '{D}' --out '{R}'", values_));
    ASSERT_EQ(map.exit_code, 0) << map.output;
  }

  // A scenario: small_loop with `line` replaced by `with` (so the rest stays valid).
  void Scenario(const std::string& name, const std::string& line, const std::string& with) {
    std::string text = ReadBytes(w_ / "scenario.yaml");
    const std::size_t at = text.find(line);
    ASSERT_NE(at, std::string::npos) << line;
    text.replace(at, line.size(), with);
    WriteText(w_ / name, text);
  }

  void Run(const std::vector<BadInput>& table) {
    const std::map<std::string, std::string> before = Snapshot(w_);
    int index = 0;
    for (const BadInput& c : table) {
      const std::string command = Substitute(c.command, values_);
      const std::string expected = Substitute(c.expected, values_);
      SCOPED_TRACE("case " + std::to_string(index++) + ": camnet " + command);
      const CliResult r = RunCamnet(command);
      EXPECT_NE(r.exit_code, 0) << r.output;
      EXPECT_THAT(r.output, ::testing::HasSubstr(expected));
      EXPECT_THAT(r.output, ::testing::Not(::testing::HasSubstr("terminate called")));
      const std::map<std::string, std::string> after = Snapshot(w_);
      if (after != before) {
        for (const auto& [name, bytes] : after) {
          const auto it = before.find(name);
          if (it == before.end()) ADD_FAILURE() << "created " << name;
          if (it != before.end() && it->second != bytes) ADD_FAILURE() << "changed " << name;
        }
        for (const auto& [name, bytes] : before) {
          if (after.count(name) == 0) ADD_FAILURE() << "removed " << name;
        }
        return;  // the later cases would report the same difference
      }
    }
  }

  fs::path w_;
  std::map<std::string, std::string> values_;
};

// Outputs that are, lie inside or contain an input: refused before anything is read or written.
TEST_F(BadInputTable, OutputsThatWouldDestroyAnInputAreRefused) {
  MakeDataset(/*results=*/true);
  fs::create_symlink(w_ / "data", w_ / "data_link");
  fs::create_symlink(w_ / "data", w_ / "r.partial");
  WriteText(w_ / "map.yaml", "pipeline: {}\n");
  Run({
      {"map --dataset '{D}' --out '{D}/groundtruth'", "lies inside the input --dataset"},
      {"map --dataset '{D}' --out '{D}'", "is the input --dataset"},
      {"map --dataset '{D}' --out '{W}'", "contains the input --dataset"},
      {"map --dataset '{D}' --out '{D}/'", "is the input --dataset"},
      {"map --dataset '{D}' --out '{W}/data_link/results'", "lies inside the input --dataset"},
      {"map --dataset '{W}/data_link' --out '{D}/x'", "lies inside the input --dataset"},
      {"map --dataset '{D}' --out '{W}/../' ", "contains the input --dataset"},
      {"map --dataset '{D}' --config '{W}/map.yaml' --out '{W}/map.yaml'", "is the input --config"},
      {"map --dataset '{W}/r.partial' --out '{W}/r'",
       "--out's staging folder '{W}/r.partial' ({D}) is the input --dataset"},
      {"compare --dataset '{D}' --out '{D}/compare'", "lies inside the input --dataset"},
      {"compare --dataset '{D}' --out '{W}'", "contains the input --dataset"},
      {"crlb --dataset '{D}' --out '{D}/crlb'", "lies inside the input --dataset"},
      {"eval --dataset '{D}' --results '{R}' --out '{D}/dataset.yaml'",
       "lies inside the input --dataset"},
      {"eval --dataset '{D}' --results '{R}' --out '{R}/cameras.yaml'", "is the input --results"},
      {"eval --dataset '{D}' --results '{R}' --out '{R}/trajectory.tum'", "is the input --results"},
      {"posegraph --g2o '{G}' --out '{G}'", "is the input --g2o"},
      {"posegraph --g2o '{G}' --out '{W}/data/../graph.g2o'", "is the input --g2o"},
      {"calibrate --dataset '{D}' --out '{D}/intrinsics'", "lies inside the input --dataset"},
      // calibrate replaces its output folder as a whole: one holding anything but cam<i>.yaml
      // files is refused before the run, never emptied.
      {"calibrate --dataset '{D}' --out '{R}'", "which is not a cam<i>.yaml file"},
      {"calibrate --dataset '{D}' --out '{W}/map.yaml'", "exists and is not a folder"},
      {"calibrate --dataset '{W}/r.partial' --out '{W}/r'",
       "--out's staging folder '{W}/r.partial' ({D}) is the input --dataset"},
      {"simulate --scenario '{S}' --out '{W}' --overwrite", "contains the input --scenario"},
      {"simulate --scenario '{S}' --out '{S}'", "is the input --scenario"},
      {"experiment nees --scenario '{S}' --seeds 1 --out '{S}'", "is the input --scenario"},
      {"experiment compare --scenario '{S}' --seeds 1 --out '{T}'", "is the input --scenario"},
      {"online --dataset '{D}' --out '{D}/live' < /dev/null", "lies inside the input --dataset"},
      {"target --config '{T}' --render-panel 0 --out '{T}'", "is the input --config"},
      {"detect --dataset '{D}' --config '{D}/dataset.yaml'", "is the input --config"},
  });
}

// A write that cannot succeed is an error with a non-zero exit, never a silent exit 0.
TEST_F(BadInputTable, WritesThatCannotSucceedAreErrors) {
  MakeDataset(/*results=*/true);
  Run({
      {"experiment nees --scenario '{S}' --seeds 1 --out /proc/x/a.json",
       "the folder '/proc/x' does not exist"},
      {"experiment compare --scenario '{S}' --seeds 1 --out /proc/x/a.json",
       "the folder '/proc/x' does not exist"},
      {"eval --dataset '{D}' --results '{R}' --out /proc/x/m.json",
       "the folder '/proc/x' does not exist"},
      {"posegraph --g2o '{G}' --out /proc/x/out.g2o", "the folder '/proc/x' does not exist"},
      {"target --config '{T}' --render-panel 0 --out /proc/x/p.png", "does not exist"},
      {"map -q --dataset '{D}' --out /proc/x/results", "cannot create '/proc/x/results.partial'"},
      {"simulate -q --scenario '{S}' --out /proc/x/data", "/proc/x"},
  });
}

// Thread counts past the cap, in flags and in config files, are refused by name with the range;
// none reaches a pool that would crash or a detector that would find nothing.
TEST_F(BadInputTable, ThreadCountsPastTheCapAreRefused) {
  MakeDataset(/*results=*/false);
  WriteText(w_ / "detector_threads.yaml", "detector:\n  nthreads: 100000\n");
  WriteText(w_ / "detector_zero.yaml", "detector:\n  nthreads: 0\n");
  WriteText(w_ / "map_smoother_threads.yaml", "smoother:\n  num_threads: 100000\n");
  WriteText(w_ / "map_workers.yaml", "pipeline:\n  detection_workers: 100000\n");
  WriteText(w_ / "map_detector.yaml", "detector:\n  nthreads: 100000\n");
  Run({
      {"simulate --scenario '{S}' --out '{W}/x' --render --threads 100000", "--threads"},
      {"detect --dataset '{D}' --config '{W}/detector_threads.yaml'",
       "{W}/detector_threads.yaml:2:13: detector.nthreads: DetectorOptions::nthreads = 100000: "
       "must be in [1, 256]"},
      {"detect --dataset '{D}' --config '{W}/detector_zero.yaml'", "nthreads = 0"},
      {"detect --dataset '{D}' -j 0", "--threads"},
      {"detect --dataset '{D}' -j 100000", "--threads"},
      {"compare --dataset '{D}' --out '{W}/c' --threads 100000", "--threads"},
      {"posegraph --g2o '{G}' --out '{W}/o.g2o' --threads 100000", "--threads"},
      {"experiment nees --scenario '{S}' --seeds 2 --threads 100000", "--threads"},
      {"experiment compare --scenario '{S}' --seeds 2 --threads 0", "--threads"},
      {"map --dataset '{D}' --out '{W}/m' --config '{W}/map_smoother_threads.yaml'",
       "map_smoother_threads.yaml:2"},
      {"map --dataset '{D}' --out '{W}/m' --config '{W}/map_workers.yaml'",
       "detection_workers must be in [1, 256]"},
      {"map --dataset '{D}' --out '{W}/m' --config '{W}/map_detector.yaml'",
       "nthreads = 100000: must be in [1, 256]"},
  });
}

// Counts and sizes that would loop or allocate without bound are capped with file:line.
TEST_F(BadInputTable, CountsAndSizesPastTheirCapsAreRefused) {
  MakeDataset(/*results=*/false);
  Scenario("laps_huge.yaml", "laps: 2", "laps: 100000000");
  Scenario("laps_zero.yaml", "laps: 2", "laps: 0");
  Scenario("step.yaml", "observation: {pixel_sigma: 0.3}",
           "observation: {pixel_sigma: 0.3}\nmotion: {step_length_m: 1.0e-9}");
  Scenario("interval.yaml", "observation: {pixel_sigma: 0.3}",
           "observation: {pixel_sigma: 0.3}\nmotion: {image_interval_s: 1.0e-9}");
  Scenario("calib_images.yaml", "images: 30", "images: 100000000");
  Scenario("resolution.yaml", "resolution: [640, 480]", "resolution: [100000, 100000]");
  Scenario("resolution_zero.yaml", "resolution: [640, 480]", "resolution: [0, 480]");
  Scenario("seed.yaml", "seed: 1", "seed: -1");
  Scenario("supersample.yaml", "observation: {pixel_sigma: 0.3}",
           "observation: {pixel_sigma: 0.3}\nrender: {supersample: 100}");
  Scenario("far.yaml", "    - [8.0, 4.0]\n", "    - [8.0, 4.0e7]\n");
  Scenario("long_lap.yaml", "    - [8.0, 2.0]\n",
           "    - [8.0, 2.0]\n    - [8.0, 4.0e3]\n    - [8.0, 2.0]\n");
  {
    std::string text = ReadBytes(w_ / "long_lap.yaml");
    text.replace(text.find("laps: 2"), 7, "laps: 1000");
    WriteText(w_ / "long.yaml", text);
  }
  WriteText(w_ / "map_iterations.yaml", "smoother:\n  max_iterations: 1000000000\n");
  WriteText(w_ / "map_calibration.yaml", "pipeline:\n  calibration_images: 100000000\n");
  Run({
      {"simulate --scenario '{W}/laps_huge.yaml' --out '{W}/x'",
       "{W}/laps_huge.yaml:42:9: route.laps: laps must be in [1, 1000]"},
      {"simulate --scenario '{W}/laps_zero.yaml' --out '{W}/x'", "laps must be in [1, 1000]"},
      {"simulate --scenario '{W}/step.yaml' --out '{W}/x'",
       "step.yaml:17:9: motion: MotionOptions: step_length_m = 1e-09: must be in [0.001, 1000]"},
      {"simulate --scenario '{W}/interval.yaml' --out '{W}/x'", "image_interval_s = 1e-09"},
      {"simulate --scenario '{W}/calib_images.yaml' --out '{W}/x'",
       "num_images must be in [1, 10000]"},
      {"simulate --scenario '{W}/resolution.yaml' --out '{W}/x'", "at most 16384 px a side"},
      {"simulate --scenario '{W}/resolution_zero.yaml' --out '{W}/x'",
       "image size must be positive"},
      {"simulate --scenario '{W}/seed.yaml' --out '{W}/x'", "seed must be >= 0"},
      {"simulate --scenario '{W}/supersample.yaml' --out '{W}/x'", "supersample"},
      {"simulate --scenario '{W}/far.yaml' --out '{W}/x'",
       "far.yaml): StepsThroughWaypoints: the route needs more than 5000000 steps"},
      {"simulate --scenario '{W}/long.yaml' --out '{W}/x'",
       "1000 laps of 80200 steps are more than the 5000000 odometry steps"},
      {"experiment nees --scenario '{W}/laps_huge.yaml' --seeds 1", "laps must be in [1, 1000]"},
      {"calibrate --dataset '{D}' --out '{W}/c' --max-images 100000000",
       "--max-images = 100000000: must be in [1, 10000]"},
      {"experiment nees --scenario '{S}' --seeds 1000000", "--seeds"},
      {"posegraph --g2o '{G}' --out '{W}/o.g2o' --max-iterations 1000000000", "--max-iterations"},
      {"map --dataset '{D}' --out '{W}/m' --config '{W}/map_iterations.yaml'", "max_iterations"},
      {"map --dataset '{D}' --out '{W}/m' --config '{W}/map_calibration.yaml'",
       "calibration_images must be <= 10000"},
  });
}

// Malformed files and arguments: the file, line or option named, nothing written.
TEST_F(BadInputTable, MalformedFilesAndArgumentsAreNamed) {
  MakeDataset(/*results=*/false);
  WriteText(w_ / "map_unknown.yaml", "pipeline:\n  bogus: 1\n");
  WriteText(w_ / "syntax.yaml", "name: [unclosed\n");
  WriteText(w_ / "bad.g2o", "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 7 1 0 0 1 0 0 1 0 1\n");
  WriteText(w_ / "garbage.g2o", "this is not a pose graph\n");
  WriteText(w_ / "empty.g2o", "");
  WriteText(w_ / "garbage.events", "garbage line\n");
  WriteText(w_ / "target_bad.yaml", "family: tag36h11\nbogus_key: 1\n");
  Scenario("world.yaml", "type: waypoints", "type: spaceship");
  Scenario("no_target.yaml", "target: target.yaml", "target: missing.yaml");
  fs::create_directories(w_ / "empty_results");
  fs::create_directories(w_ / "bad_data");
  fs::copy(w_ / "data", w_ / "bad_data", fs::copy_options::recursive);
  {
    std::string odometry = ReadBytes(w_ / "bad_data/odometry.csv");
    const std::size_t second = odometry.find('\n', odometry.find('\n') + 1);
    odometry.insert(second + 1, "12,not,a,number\n");
    WriteText(w_ / "bad_data/odometry.csv", odometry);
  }
  Run({
      {"map --dataset '{W}/missing' --out '{W}/m'", "--dataset"},
      {"map --dataset '{D}' --out '{W}/m' --config '{W}/map_unknown.yaml'",
       "map_unknown.yaml:2:3: pipeline: unknown key 'bogus'"},
      {"map --dataset '{D}' --out '{W}/m' --backend nonsense", "nonsense"},
      {"map --dataset '{W}/bad_data' --out '{W}/m'", "odometry.csv:3"},
      {"posegraph --g2o '{W}/bad.g2o' --out '{W}/o.g2o'", "bad.g2o:2"},
      {"posegraph --g2o '{W}/garbage.g2o' --out '{W}/o.g2o'", "garbage.g2o:1"},
      {"posegraph --g2o '{W}/empty.g2o' --out '{W}/o.g2o'", "empty.g2o"},
      {"eval --dataset '{D}' --results '{W}/empty_results'",
       "empty_results/cameras.yaml: cannot open file"},
      {"simulate --scenario '{W}/world.yaml' --out '{W}/x'", "unknown world type 'spaceship'"},
      {"simulate --scenario '{W}/no_target.yaml' --out '{W}/x'", "does not exist"},
      {"simulate --scenario '{W}/syntax.yaml' --out '{W}/x'", "syntax.yaml:"},
      {"online --dataset '{D}' --out '{W}/o' < '{W}/garbage.events'", "stdin:1"},
      {"calibrate --chessboard 9y6 --images '{W}/*.png' --out '{W}/c.yml'",
       "--chessboard must look like 9x6"},
      {"calibrate --dataset '{D}' --out '{W}/c' --distortion k9", "unknown coefficient 'k9'"},
      {"target --config '{W}/target_bad.yaml'", "target_bad.yaml:2"},
      {"experiment nees --scenario '{S}' --shared-error bogus", "--shared-error"},
      {"eval --dataset '{D}' --results '{W}/missing'", "--results"},
  });
}

// Files that do not belong together: a results folder scored against another dataset, ground
// truth that does not overlap the run in time, paths in data files that leave their folder,
// and a g2o file whose information is not positive definite without the repair option.
TEST_F(BadInputTable, FilesThatDoNotBelongTogetherAreRefused) {
  MakeDataset(/*results=*/true);
  const CliResult other =
      RunCamnet(Substitute("simulate -q --scenario {S} --seed 4 --out '{W}/other'", values_));
  ASSERT_EQ(other.exit_code, 0) << other.output;
  // The same data with its ground truth 10^6 s later.
  fs::copy(w_ / "data", w_ / "late_truth", fs::copy_options::recursive);
  {
    std::istringstream in(ReadBytes(w_ / "late_truth/groundtruth/robot.csv"));
    std::string line, text;
    while (std::getline(in, line)) {
      if (!line.empty() && line[0] != '#') {
        const std::size_t comma = line.find(',');
        line = std::to_string(std::stoll(line.substr(0, comma)) + 1'000'000'000'000'000) +
               line.substr(comma);
      }
      text += line + "\n";
    }
    WriteText(w_ / "late_truth/groundtruth/robot.csv", text);
    fs::remove(w_ / "late_truth/groundtruth/robot.tum");
  }
  // Image lists naming files outside the dataset.
  for (const char* name : {"escape", "absolute"}) {
    fs::copy(w_ / "data", w_ / name, fs::copy_options::recursive);
  }
  WriteText(w_ / "escape/cam0/data.csv", "#timestamp [ns],filename\n1000000000,../../graph.g2o\n");
  WriteText(w_ / "absolute/cam0/data.csv",
            "#timestamp [ns],filename\n1000000000," + (w_ / "graph.g2o").string() + "\n");
  // A results folder whose camera names its intrinsics outside it.
  fs::copy(w_ / "results", w_ / "results_escape", fs::copy_options::recursive);
  {
    std::string yaml = ReadBytes(w_ / "results_escape/cameras.yaml");
    const std::string from = "intrinsics: \"intrinsics/cam0.yaml\"";
    ASSERT_NE(yaml.find(from), std::string::npos) << yaml;
    yaml.replace(yaml.find(from), from.size(), "intrinsics: \"../results/intrinsics/cam0.yaml\"");
    WriteText(w_ / "results_escape/cameras.yaml", yaml);
  }
  WriteText(w_ / "indefinite.g2o",
            "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n");
  WriteText(w_ / "negative.g2o",
            "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 -1 0 0 -1 0 -1\n");
  Run({
      {"eval --dataset '{W}/other' --results '{R}'",
       "results folder '{R}' was computed from dataset \"small_loop\" with identity fnv1a64:"},
      {"eval --dataset '{W}/late_truth' --results '{R}'", "they do not overlap in time"},
      {"map --dataset '{W}/escape' --out '{W}/m'",
       "cam0/data.csv:2: filename '../../graph.g2o': the path '../../graph.g2o' leaves its "
       "folder"},
      {"map --dataset '{W}/absolute' --out '{W}/m'",
       "cam0/data.csv:2: filename '{W}/graph.g2o': "
       "absolute path"},
      {"eval --dataset '{D}' --results '{W}/results_escape'", "results_escape/cameras.yaml:"},
      {"posegraph --g2o '{W}/indefinite.g2o' --out '{W}/o.g2o'",
       "indefinite.g2o:3:20: information matrix is not positive definite (camnet posegraph "
       "--repair-information"},
      {"posegraph --g2o '{W}/negative.g2o' --out '{W}/o.g2o' --repair-information",
       "negative.g2o:3:20: information matrix cannot be repaired"},
  });
}

// Detections belong to their images: a corner outside its camera's image (whose size the
// images, the ground truth or --image-size tell) is refused with the line, the corner and the
// size, by every command that reads the dataset; images of another size than the ground
// truth's are refused too. (`calibrate` accepted 8x8 images with corners at u = 274.)
TEST_F(BadInputTable, DetectionsOutsideTheirImagesAreRefused) {
  MakeDataset(/*results=*/true);
  const auto edit = [&](const fs::path& file, const std::string& from, const std::string& to) {
    std::string text = ReadBytes(file);
    ASSERT_NE(text.find(from), std::string::npos) << from << " not in " << file;
    text.replace(text.find(from), from.size(), to);
    WriteText(file, text);
  };
  // Camera 0's ground truth says 8x8.
  fs::copy(w_ / "data", w_ / "tiny_truth", fs::copy_options::recursive);
  edit(w_ / "tiny_truth/groundtruth/cameras.yaml", "resolution: [640, 480]", "resolution: [8, 8]");
  // Camera 0 has one 8x8 image (and the ground truth 640x480, or 8x8 too).
  GrayImage tiny;
  tiny.width = 8;
  tiny.height = 8;
  tiny.pixels.assign(64, 200);
  for (const char* name : {"tiny_images", "mismatch"}) {
    const fs::path dir = w_ / name;
    fs::copy(w_ / "data", dir, fs::copy_options::recursive);
    WriteText(dir / "cam0/data.csv", "#timestamp [ns],filename\n30151179166,30151179166.png\n");
    WritePng(dir / "cam0/data/30151179166.png", tiny);
    edit(dir / "dataset.yaml", "{id: 0, images: 0}", "{id: 0, images: 1}");
  }
  edit(w_ / "tiny_images/groundtruth/cameras.yaml", "resolution: [640, 480]", "resolution: [8, 8]");
  // A live run whose setup says 8x8 and whose first event is a detection at u = 274.
  WriteText(w_ / "setup8.yaml", "target: target.yaml\nimage_size: [8, 8]\n");
  {
    std::string rows;
    for (int k = 0; k < 4; ++k) {
      rows += "detection,0,1000000000,0," + std::to_string(k) + "," + std::to_string(274 + k) +
              ",3.5\n";
    }
    WriteText(w_ / "outside.events", rows);
  }
  const std::string outside =
      "px lies outside the 8x8 image of camera 0 (u in [-0.5, 7.5], v in "
      "[-0.5, 7.5]; size from ";
  Run({
      {"calibrate --dataset '{W}/tiny_truth' --out '{W}/c'",
       "tiny_truth/detections.csv:2: corner 0 of tag 0 at ("},
      {"calibrate --dataset '{W}/tiny_images' --out '{W}/c'",
       outside + "{W}/tiny_images/cam0/data/30151179166.png)"},
      {"calibrate --dataset '{D}' --image-size 8x8 --out '{W}/c'", outside + "--image-size 8x8)"},
      {"map --dataset '{W}/tiny_truth' --out '{W}/m'",
       outside + "{W}/tiny_truth/groundtruth/cameras.yaml (resolution of camera 0))"},
      {"compare --dataset '{W}/tiny_images' --out '{W}/m'", outside},
      {"eval --dataset '{W}/tiny_truth' --results '{R}'", outside},
      {"online --setup '{W}/setup8.yaml' --out '{W}/o' < '{W}/outside.events'",
       "stdin:1: detections of camera 0 at 1000000000 ns: corner 0 of tag 0 at (274, 3.5) px lies "
       "outside the 8x8 image of camera 0"},
      {"map --dataset '{W}/mismatch' --out '{W}/m'",
       "mismatch/cam0/data/30151179166.png: the image is 8x8 px, but {W}/mismatch/groundtruth/"
       "cameras.yaml gives camera 0 a resolution of 640x480: the images and the ground truth do "
       "not belong together"},
  });
}

}  // namespace
}  // namespace camnet::testing
