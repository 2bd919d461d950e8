// The output guard: an output that is, lies inside or contains an input is refused, whatever
// the spelling (relative, `..`, trailing separator, a symlink); everything else passes.

#include "camnet/io/output_guard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace camnet {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class OutputGuard : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("camnet_output_guard_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "data" / "groundtruth");
    std::ofstream(root_ / "data" / "dataset.yaml") << "name: x\n";
    std::ofstream(root_ / "graph.g2o") << "VERTEX_SE2 0 0 0 0\n";
    fs::create_symlink(root_ / "data", root_ / "link");
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string Refusal(const fs::path& out, const fs::path& input) {
    try {
      CheckOutputPath(out, "--out", {{input, "--in"}});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  fs::path root_;
};

TEST_F(OutputGuard, RefusesTheInputItself) {
  EXPECT_THAT(Refusal(root_ / "graph.g2o", root_ / "graph.g2o"), HasSubstr("is the input --in"));
  EXPECT_THAT(Refusal(root_ / "data/", root_ / "data"), HasSubstr("is the input"));
  EXPECT_THAT(Refusal(root_ / "data/groundtruth/../", root_ / "data"), HasSubstr("is the input"));
}

TEST_F(OutputGuard, RefusesAPathInsideAnInputFolder) {
  const std::string message = Refusal(root_ / "data/groundtruth", root_ / "data");
  EXPECT_THAT(message, HasSubstr("lies inside the input --in"));
  // Both paths are named.
  EXPECT_THAT(message, HasSubstr((root_ / "data/groundtruth").string()));
  EXPECT_THAT(message, HasSubstr((root_ / "data").string()));
  EXPECT_THAT(Refusal(root_ / "data/new/deeper/file.json", root_ / "data"),
              HasSubstr("lies inside"));
}

TEST_F(OutputGuard, RefusesAFolderThatContainsAnInput) {
  EXPECT_THAT(Refusal(root_, root_ / "data"), HasSubstr("contains the input"));
  EXPECT_THAT(Refusal(root_ / "data", root_ / "data/dataset.yaml"), HasSubstr("contains"));
}

TEST_F(OutputGuard, SeesThroughSymlinks) {
  EXPECT_THAT(Refusal(root_ / "link/groundtruth", root_ / "data"), HasSubstr("lies inside"));
  EXPECT_THAT(Refusal(root_ / "data/x", root_ / "link"), HasSubstr("lies inside"));
}

TEST_F(OutputGuard, SeesThroughRelativePaths) {
  const fs::path saved = fs::current_path();
  fs::current_path(root_);
  EXPECT_THAT(Refusal("data/groundtruth", root_ / "data"), HasSubstr("lies inside"));
  EXPECT_THAT(Refusal(".", "data"), HasSubstr("contains"));
  fs::current_path(saved);
}

TEST_F(OutputGuard, PassesOutputsBesideTheInputs) {
  EXPECT_EQ(Refusal(root_ / "results", root_ / "data"), "");
  // A common prefix of the name is not containment.
  EXPECT_EQ(Refusal(root_ / "data2", root_ / "data"), "");
  EXPECT_EQ(Refusal(root_ / "dat", root_ / "data"), "");
  EXPECT_NO_THROW(CheckOutputPath(root_ / "x", "--out", {{"", "--config"}}));
}

TEST_F(OutputGuard, ChecksEveryInput) {
  EXPECT_THROW(CheckOutputPath(root_ / "graph.g2o", "--out",
                               {{root_ / "data", "--a"}, {root_ / "graph.g2o", "--b"}}),
               std::invalid_argument);
}

TEST_F(OutputGuard, AFileOutputNeedsAnExistingFolder) {
  EXPECT_NO_THROW(CheckOutputFolderExists(root_ / "m.json", "--out"));
  try {
    CheckOutputFolderExists("/proc/x/a.json", "--out");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("the folder '/proc/x' does not exist"));
  }
  EXPECT_THROW(CheckOutputFolderExists(root_ / "graph.g2o" / "a.json", "--out"),
               std::invalid_argument);
}

}  // namespace
}  // namespace camnet
