// The camnet executable end to end: help, version, target summary and panel rendering, errors.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/cli_support.h"

namespace camnet::testing {
namespace {

using ::testing::HasSubstr;

TEST(CamnetCli, HelpListsTheSubcommands) {
  const CliResult r = RunCamnet("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("version"));
  EXPECT_THAT(r.output, HasSubstr("target"));
}

TEST(CamnetCli, VersionNamesEveryLibraryAndSuiteSparse) {
  const CliResult r = RunCamnet("version");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* lib : {"camnet", "Eigen", "Ceres", "OpenCV", "AprilTag", "yaml-cpp",
                          "nlohmann-json", "CLI11", "spdlog"}) {
    EXPECT_THAT(r.output, HasSubstr(lib));
  }
  // Debian's Ceres is built with SuiteSparse; the smoother relies on it.
  EXPECT_THAT(r.output, HasSubstr("SuiteSparse: yes"));
}

TEST(CamnetCli, TargetSummaryCountsThePapersTarget) {
  const CliResult r = RunCamnet("target --config config/target_paper.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("54"));
  EXPECT_THAT(r.output, HasSubstr("216"));
}

TEST(CamnetCli, RenderPanelWritesAPng) {
  const auto out = std::filesystem::temp_directory_path() / "camnet_cli_panel0.png";
  std::filesystem::remove(out);
  const CliResult r =
      RunCamnet("target --config config/target_paper.yaml --render-panel 0 --dpi 100 --out '" +
                out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(out));
  // A PNG file starts with the 8-byte signature.
  std::ifstream in(out, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::filesystem::remove(out);
}

TEST(CamnetCli, BadConfigFailsWithFileAndLine) {
  const auto bad = std::filesystem::temp_directory_path() / "camnet_cli_bad_target.yaml";
  std::ofstream(bad) << "family: tag36h11\nbogus_key: 1\n";
  const CliResult r = RunCamnet("target --config '" + bad.string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr(bad.string() + ":"));
  std::filesystem::remove(bad);
}

TEST(CamnetCli, UnknownSubcommandIsAnError) {
  const CliResult r = RunCamnet("no-such-command");
  EXPECT_NE(r.exit_code, 0);
}

// --repair-information: a file with an indefinite information matrix is repaired, reported and
// optimized; without the flag it is refused.
TEST(CamnetCli, PosegraphRepairsInformationThatIsNotPositiveDefinite) {
  const auto dir = std::filesystem::temp_directory_path() / "camnet_cli_posegraph_repair";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "in.g2o") << "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0.9 0.1 0\n"
                                   "VERTEX_SE2 2 2.1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
                                   "EDGE_SE2 1 2 1 0 0 1 0 0 -1 0 1\nFIX 0\n";
  const std::string args = "posegraph --g2o '" + (dir / "in.g2o").string() + "' --out '" +
                           (dir / "out.g2o").string() + "'";
  const CliResult refused = RunCamnet(args);
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_THAT(refused.output, HasSubstr("--repair-information"));
  const CliResult r = RunCamnet(args + " --repair-information");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("information repair: 1 matrices not positive definite"));
  EXPECT_THAT(r.output, HasSubstr("largest change on line 5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out.g2o"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camnet::testing
