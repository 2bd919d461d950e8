// apps/scripts/camera_error_arc.py end to end: three simulated runs of the small loop, each
// through `camnet compare`, then the script over them. Its per-camera NEES column must be the
// mean of the NEES that camnet's own evaluation wrote to each run's metrics.json, and bad input
// must end with a message that names what is wrong.

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_support.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using testing::RunCamnet;
using testing::RunInSourceDir;

// "c3" and the like (+=, not "c" + std::to_string: GCC 12 warns falsely on the latter).
std::string Name(const char* prefix, int seed) {
  std::string name = prefix;
  name += std::to_string(seed);
  return name;
}

// The script with these arguments, each quoted (built with +=: GCC 12 warns falsely on chains
// of std::string operator+).
std::string Script(std::initializer_list<std::string> args) {
  std::string command = "/usr/bin/python3 apps/scripts/camera_error_arc.py";
  for (const std::string& a : args) {
    command += " '";
    command += a;
    command += "'";
  }
  return command;
}

class CameraErrorArcScript : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test of this file as its own process, in parallel: one folder each.
    dir_ = new fs::path(fs::path(::testing::TempDir()) / Name("camnet_cli_arc_script_", getpid()));
    fs::remove_all(*dir_);
    for (int seed = 1; seed <= 3; ++seed) {
      const fs::path data = *dir_ / Name("d", seed);
      const fs::path out = *dir_ / Name("c", seed);
      const auto sim = RunCamnet("simulate -q --scenario tests/pipeline/small_loop.yaml --seed " +
                                 std::to_string(seed) + " --out '" + data.string() + "'");
      ASSERT_EQ(sim.exit_code, 0) << sim.output;
      const auto cmp = RunCamnet("compare --quiet --dataset '" + data.string() + "' --out '" +
                                 out.string() + "'");
      ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string Data() { return (*dir_ / "d1").string(); }
  static std::string RunDir(int seed) { return (*dir_ / Name("c", seed)).string(); }
  static fs::path* dir_;
};

fs::path* CameraErrorArcScript::dir_ = nullptr;

TEST_F(CameraErrorArcScript, NeesColumnIsTheMeanOfTheEvaluatedNees) {
  const auto r = RunInSourceDir(Script({Data(), RunDir(1), RunDir(2), RunDir(3)}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("smoother, 3 runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("intrinsics z^2"), std::string::npos) << r.output;

  // camnet's own per-camera NEES, averaged over the runs.
  std::map<int, double> sum;
  std::map<int, int> count;
  for (int seed = 1; seed <= 3; ++seed) {
    std::ifstream in(*dir_ / Name("c", seed) / "metrics.json");
    const nlohmann::json m = nlohmann::json::parse(in);
    for (const auto& c : m["smoother"]["cameras"]) {
      sum[c["cam"].get<int>()] += c["nees"].get<double>();
      ++count[c["cam"].get<int>()];
    }
  }
  ASSERT_FALSE(sum.empty());
  // Rows: "cam runs | slope slope quad ± se quad ± se | own mean | var var".
  std::istringstream lines(r.output);
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) {
    std::istringstream row(line);
    int cam = -1, runs = 0;
    if (!(row >> cam >> runs) || count.count(cam) == 0) continue;
    const std::string rest = line.substr(line.find('|', line.find('|') + 1) + 1);
    const double own = std::stod(rest);
    EXPECT_EQ(runs, count[cam]) << line;
    EXPECT_NEAR(own, sum[cam] / count[cam], 0.006 + 1e-3 * own) << line;  // printed to 2 decimals
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(sum.size())) << r.output;
}

TEST_F(CameraErrorArcScript, BadInputNamesWhatIsWrong) {
  auto r = RunInSourceDir(Script({Data(), RunDir(1)}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("at least two runs"), std::string::npos) << r.output;
  r = RunInSourceDir(Script({Data(), RunDir(1), RunDir(2), (*dir_ / "nowhere").string()}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nowhere/smoother/cameras.yaml"), std::string::npos) << r.output;
  r = RunInSourceDir(Script({"--backend", "kalman", Data(), RunDir(1), RunDir(2)}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--backend takes smoother or ekf"), std::string::npos) << r.output;
}

// demo_report.py's floor-chart outline: a covariance that is nothing but a turn about the
// world's vertical axis through the origin bends the 3-sigma ellipse onto the circle through the
// camera (every point as far from the origin as the camera); one with no turn in it stays the
// plain ellipse.
TEST(DemoReportScript, FloorChartOutlineFollowsTheTurn) {
  const std::string check =
      "import sys, math; sys.path.insert(0, 'apps/scripts'); import numpy as np; "
      "import demo_report as d; "
      "t = np.array([30.0, 4.0, 2.0]); s = 0.1; "
      "J = np.array([-t[1], t[0], 0, 0, 0, 1.0]); "
      "P = s * s * np.outer(J, J) + 1e-10 * np.eye(6); "
      "x, y = d.floor_chart_outline(t, P); r = np.hypot(x, y); "
      "bent = float(np.max(np.abs(r - np.hypot(30.0, 4.0)))); "
      "ex, ey = d.ellipse(t[:2], P[:2, :2]); "
      "chord = float(np.max(np.abs(np.hypot(ex, ey) - np.hypot(30.0, 4.0)))); "
      "Q = np.diag([0.04, 0.01, 1e-4, 1e-6, 1e-6, 1e-12]); "
      "x2, y2 = d.floor_chart_outline(t, Q); ex2, ey2 = d.ellipse(t[:2], Q[:2, :2]); "
      "plain = float(max(np.max(np.abs(x2 - ex2)), np.max(np.abs(y2 - ey2)))); "
      "print('bent', bent, 'chord', chord, 'plain', plain); "
      "sys.exit(0 if bent < 1e-3 and chord > 0.5 and plain < 1e-6 else 1)";
  std::string command = "/usr/bin/python3 -c \"";
  command += check;
  command += "\"";
  const auto r = RunInSourceDir(command);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace camnet
