// `camnet online` as a user (or a robot) runs it: a dataset piped through it gives exactly
// `camnet map`'s results folder; the estimate comes out after every event; a stream cut in
// the middle, or stopped by SIGTERM, still leaves a complete, readable results folder; bad
// lines name their line, and --skip-bad-lines goes on.

#include <gtest/gtest.h>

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
using testing::CamnetBinary;
using testing::RunCamnet;
using testing::RunInSourceDir;

// The pieces joined (GCC 12 warns falsely on "..." + std::string&& chains).
std::string Concat(std::initializer_list<std::string> pieces) {
  std::string out;
  for (const std::string& p : pieces) out += p;
  return out;
}

std::string ShellQuoted(const fs::path& p) { return Concat({"'", p.string(), "'"}); }

std::string Bin() { return ShellQuoted(CamnetBinary()); }

// A fresh folder with a simulated dataset per test (ctest runs tests as parallel processes).
fs::path OnlineWorkspace() {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(::testing::TempDir()) / Concat({"camnet_cli_online_", test->name()});
  fs::remove_all(d);
  fs::create_directories(d);
  const auto r =
      RunCamnet(Concat({"simulate -q --scenario tests/pipeline/small_loop.yaml --seed 2 --out ",
                        ShellQuoted(d / "data")}));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return d;
}

std::string Read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file under a and b, with the same bytes.
void ExpectSameFolder(const fs::path& a, const fs::path& b) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(Read(entry.path()), Read(b / rel)) << rel << " differs";
    ++files;
  }
  int other = 0;
  for (const auto& entry : fs::recursive_directory_iterator(b)) other += entry.is_regular_file();
  EXPECT_EQ(files, other);
  EXPECT_GT(files, 10);
}

TEST(CamnetOnline, APipedDatasetGivesExactlyMapsResults) {
  const fs::path d = OnlineWorkspace();
  const std::string data = ShellQuoted(d / "data");
  ASSERT_EQ(RunCamnet(Concat({"map -q --dataset ", data, " --backend both --out ",
                              ShellQuoted(d / "map")}))
                .exit_code,
            0);
  const auto r = RunInSourceDir(Concat(
      {Bin(), " events --dataset ", data, " | ", Bin(), " online -q --dataset ", data,
       " --backend both --out ", ShellQuoted(d / "online"), " > ", ShellQuoted(d / "stdout.txt")}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectSameFolder(d / "map", d / "online");
  // One robot line per odometry record and per image's detections, each a TUM line and a 3x3
  // covariance; the map at the end.
  std::istringstream out(Read(d / "stdout.txt"));
  int robot_lines = 0;
  bool map = false;
  for (std::string line; std::getline(out, line);) {
    std::istringstream fields(line);
    std::string kind;
    fields >> kind;
    if (kind == "map") map = true;
    if (kind != "robot") continue;
    ++robot_lines;
    int n = 0;
    for (double v; fields >> v;) ++n;
    EXPECT_EQ(n, 17) << line;
  }
  std::istringstream events(RunInSourceDir(Concat({Bin(), " events --dataset ", data})).output);
  int expected = 0;
  std::string previous;
  for (std::string line; std::getline(events, line);) {
    if (line.rfind("odometry", 0) == 0) ++expected;
    if (line.empty() && previous.rfind("detection", 0) == 0) ++expected;  // an image ends
    previous = line;
  }
  EXPECT_EQ(robot_lines, expected);
  EXPECT_TRUE(map);
}

TEST(CamnetOnline, ACutStreamLeavesACompleteReadableFolder) {
  const fs::path d = OnlineWorkspace();
  const std::string data = ShellQuoted(d / "data");
  const auto r = RunInSourceDir(
      Concat({Bin(), " events --dataset ", data, " | head -n 3000 | ", Bin(),
              " online -q --dataset ", data, " --out ", ShellQuoted(d / "cut"), " > /dev/null"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const MappingResults results = ReadMappingResults(d / "cut");
  EXPECT_FALSE(results.estimate.trajectory.empty());
  EXPECT_FALSE(fs::exists(d / "cut.partial"));
  const auto e =
      RunCamnet(Concat({"eval --dataset ", data, " --results ", ShellQuoted(d / "cut")}));
  EXPECT_EQ(e.exit_code, 0) << e.output;
}

TEST(CamnetOnline, SigtermWritesTheResultsAndExits) {
  const fs::path d = OnlineWorkspace();
  const std::string data = ShellQuoted(d / "data");
  // The stream stays open (sleep) after about 2000 lines, cut where an image ends: only the
  // signal ends the run, sent once the estimates come out.
  const std::string out = ShellQuoted(d / "stdout.txt");
  // "true;" ends RunInSourceDir's "cd ... &&" list, so that "&" backgrounds the pipeline alone
  // and $! is camnet's pid.
  const auto r = RunInSourceDir(
      Concat({"true; ( ", Bin(), " events --dataset ", data,
              " | awk '{print} NR >= 2000 && $0 == \"\" {exit}'; sleep 60 ) | ", Bin(),
              " online -q --dataset ", data, " --out ", ShellQuoted(d / "stopped"), " > ", out,
              " & pid=$!; for i in $(seq 100); do [ -s ", out, " ] && break; sleep 0.2; done; ",
              "sleep 1; kill -TERM $pid; wait $pid"}));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const MappingResults results = ReadMappingResults(d / "stopped");
  EXPECT_FALSE(results.estimate.trajectory.empty());
}

TEST(CamnetOnline, BadLinesNameTheirLineAndSkipBadLinesGoesOn) {
  const fs::path d = OnlineWorkspace();
  const std::string data = ShellQuoted(d / "data");
  const std::string lines =
      "printf 'odometry,0,0,0,0\\nodometry,100,0.1,0,0\\nodometry,200,x,0,0\\n"
      "odometry,300,0.1,0,0\\n' | ";
  const auto stop = RunInSourceDir(
      Concat({lines, Bin(), " online -q --dataset ", data, " --out ", ShellQuoted(d / "stop")}));
  EXPECT_EQ(stop.exit_code, 1);
  EXPECT_NE(stop.output.find("stdin:3: dx: expected a finite number, got 'x'"), std::string::npos)
      << stop.output;
  // What came before the bad line is not lost.
  EXPECT_EQ(ReadMappingResults(d / "stop").estimate.trajectory.size(), 2u);

  const auto skip = RunInSourceDir(Concat({lines, Bin(), " online -q --skip-bad-lines --dataset ",
                                           data, " --out ", ShellQuoted(d / "skip")}));
  EXPECT_EQ(skip.exit_code, 0) << skip.output;
  EXPECT_NE(skip.output.find("skipped: stdin:3"), std::string::npos) << skip.output;
  EXPECT_EQ(ReadMappingResults(d / "skip").estimate.trajectory.size(), 3u);

  const auto back =
      RunInSourceDir(Concat({"printf 'odometry,500,0,0,0\\nodometry,400,0,0,0\\n' | ", Bin(),
                             " online -q --dataset ", data, " --out ", ShellQuoted(d / "back")}));
  EXPECT_EQ(back.exit_code, 1);
  EXPECT_NE(back.output.find("stdin:2: odometry at 400 ns: time goes backwards"), std::string::npos)
      << back.output;

  const auto nothing = RunInSourceDir(Concat({"printf 'map\\n' | ", Bin(), " online -q --dataset ",
                                              data, " --out ", ShellQuoted(d / "none")}));
  EXPECT_EQ(nothing.exit_code, 1);
  EXPECT_NE(nothing.output.find("no odometry came"), std::string::npos) << nothing.output;
  EXPECT_FALSE(fs::exists(d / "none"));
}

}  // namespace
}  // namespace camnet
