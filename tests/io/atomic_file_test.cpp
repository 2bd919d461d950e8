// The one file writer: the file ends up with exactly the bytes, an older file is replaced
// whole, no temporary is left behind, and a write that cannot happen is an error naming the
// file that leaves the old file as it was.

#include "camnet/io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "dataset_test_util.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReplacesWholeFilesWithNoTemporaryLeft) {
  const fs::path dir = testing::FreshDir("atomic");
  fs::create_directories(dir);
  const fs::path file = dir / "out.txt";
  std::string bytes(100000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7 % 251);
  WriteFileAtomically(file, bytes);
  EXPECT_EQ(testing::ReadText(file), bytes);
  WriteFileAtomically(file, "short\n");
  EXPECT_EQ(testing::ReadText(file), "short\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, AFailedWriteNamesTheFileAndKeepsTheOldOne) {
  const fs::path dir = testing::FreshDir("atomic_fail");
  fs::create_directories(dir);
  const fs::path file = dir / "keep.txt";
  WriteFileAtomically(file, "old\n");
  // A folder where the temporary would go makes the write fail.
  fs::create_directories(dir / "keep.txt.tmp" / "x");
  try {
    WriteFileAtomically(file, "new\n");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::ReadText(file), "old\n");
  EXPECT_THROW(WriteFileAtomically(dir / "no_such_folder" / "f.txt", "x"), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace camnet
