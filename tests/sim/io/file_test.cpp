// sim/io/file: whole files read, and written atomically (a temporary beside
// the file, flushed, renamed; nothing of the temporary left behind).
#include "sim/io/file.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

namespace asaa::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// the names in a folder
std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

TEST(File, WriteReplacesWholeAndLeavesNoTemporary) {
  const test::ScratchDir dir("file_test_write");
  const std::string path = dir / "a.json";
  WriteFileAtomic(path, "first\n");
  WriteFileAtomic(path, std::string("second\0with a nul\n", 18));
  EXPECT_EQ(ReadTextFile(path), std::string("second\0with a nul\n", 18));
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"a.json"});
}

TEST(File, TemporaryIsBesideTheFileAndNamedForThisProcess) {
  EXPECT_EQ(TempPathFor("/x/y/summary.csv"), "/x/y/summary.csv.tmp." + std::to_string(::getpid()));
}

TEST(File, WriteIntoAMissingFolderNamesTheFile) {
  const test::ScratchDir dir("file_test_missing");
  try {
    WriteFileAtomic(dir / "no/such/folder/a.txt", "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no/such/folder/a.txt: cannot write file"));
  }
  EXPECT_TRUE(Names(dir.path()).empty());
}

TEST(File, MoveIntoPlaceReplacesAFolderWithItsFiles) {
  const test::ScratchDir dir("file_test_move");
  fs::create_directories(dir / "run.tmp/sub");
  WriteFileAtomic(dir / "run.tmp/metrics.json", "new");
  WriteFileAtomic(dir / "run.tmp/sub/clip.txt", "clip");
  fs::create_directories(dir / "run");
  WriteFileAtomic(dir / "run/old.txt", "old");
  MoveIntoPlace(dir / "run.tmp", dir / "run");
  EXPECT_EQ(ReadTextFile(dir / "run/metrics.json"), "new");
  EXPECT_EQ(ReadTextFile(dir / "run/sub/clip.txt"), "clip");
  EXPECT_FALSE(fs::exists(dir / "run/old.txt"));
  EXPECT_FALSE(fs::exists(dir / "run.tmp"));
}

TEST(File, MoveIntoPlaceOfAMissingTemporaryFailsAndKeepsTheFile) {
  const test::ScratchDir dir("file_test_move_missing");
  WriteFileAtomic(dir / "a.txt", "kept");
  std::error_code ec;
  MoveIntoPlace(dir / "a.txt.tmp", dir / "a.txt", &ec);
  EXPECT_TRUE(ec);
  EXPECT_EQ(ReadTextFile(dir / "a.txt"), "kept");
  EXPECT_THROW(MoveIntoPlace(dir / "a.txt.tmp", dir / "a.txt"), fs::filesystem_error);
}

TEST(File, ReadOfAMissingFileNamesIt) {
  try {
    (void)ReadTextFile("/nonexistent/file.txt");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/file.txt: cannot open file"));
  }
}

}  // namespace
}  // namespace asaa::sim
