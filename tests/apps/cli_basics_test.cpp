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

}  // namespace
}  // namespace camnet::testing
