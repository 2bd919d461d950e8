// A results folder is replaced whole: the new run's files only, none of an older run's left
// over, no staging folder left behind; a run that fails while writing leaves the older
// folder as it was.

#include "camnet/pipeline/results_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace camnet {
namespace {

namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("camnet_results_folder_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Touch(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

TEST(ResultsFolder, ReplacesAnOlderFolderWhole) {
  const fs::path root = Fresh("replace");
  const fs::path out = root / "results";
  ReplaceFolder(out, [](const fs::path& dir) {
    Touch(dir / "a.txt", "first");
    Touch(dir / "stale.txt", "only in the first run");
  });
  EXPECT_TRUE(fs::exists(out / "stale.txt"));
  ReplaceFolder(out, [](const fs::path& dir) { Touch(dir / "a.txt", "second"); });
  EXPECT_FALSE(fs::exists(out / "stale.txt"));
  std::ifstream in(out / "a.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator{}), 1)
      << "a staging or old folder was left behind";
  fs::remove_all(root);
}

TEST(ResultsFolder, AFailedRunLeavesTheOlderFolder) {
  const fs::path root = Fresh("fail");
  const fs::path out = root / "results";
  ReplaceFolder(out, [](const fs::path& dir) { Touch(dir / "a.txt", "good"); });
  EXPECT_THROW(ReplaceFolder(out,
                             [](const fs::path& dir) {
                               Touch(dir / "a.txt", "half");
                               throw std::runtime_error("disk full");
                             }),
               std::runtime_error);
  std::ifstream in(out / "a.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "good");
  // The failed run removed what it staged: no half folder is left for anyone to read.
  EXPECT_FALSE(fs::exists(root / "results.partial"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator{}), 1);
  // The next run clears what the failed one staged.
  ReplaceFolder(out, [](const fs::path& dir) { Touch(dir / "b.txt", "next"); });
  EXPECT_TRUE(fs::exists(out / "b.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator{}), 1);
  fs::remove_all(root);
}

TEST(ResultsFolder, RefusesToReplaceAFile) {
  const fs::path root = Fresh("file");
  Touch(root / "results", "a file");
  EXPECT_THROW(ReplaceFolder(root / "results", [](const fs::path&) {}), std::runtime_error);
  fs::remove_all(root);
}

TEST(ResultsFolder, RefusesAnOutputOrStagingFolderThatIsAnInput) {
  const fs::path root = Fresh("guard");
  fs::create_directories(root / "data");
  EXPECT_THROW(CheckResultsFolderPath(root / "data" / "results", {{root / "data", "--dataset"}}),
               std::invalid_argument);
  // "<out>.partial" is removed when a run starts: it must not be an input either.
  fs::create_directories(root / "r.partial");
  EXPECT_THROW(CheckResultsFolderPath(root / "r", {{root / "r.partial", "--dataset"}}),
               std::invalid_argument);
  EXPECT_NO_THROW(CheckResultsFolderPath(root / "results", {{root / "data", "--dataset"}}));
  fs::remove_all(root);
}

}  // namespace
}  // namespace camnet
