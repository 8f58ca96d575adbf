#include "core/io/file_util.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

TEST(StagedDir, NothingAppearsUntilCommit) {
  const fs::path final_path = fs::temp_directory_path() / "trisense_staged_test";
  fs::remove_all(final_path);
  {
    Expected<StagedDir> staged = StagedDir::Create(final_path);
    ASSERT_TRUE(staged.ok());
    ASSERT_TRUE(WriteTextFile(staged->path() / "a.txt", "hello").ok());
    EXPECT_FALSE(fs::exists(final_path));
  }
  // Destroyed without Commit: neither the folder nor its staging remains.
  EXPECT_FALSE(fs::exists(final_path));
  EXPECT_FALSE(fs::exists(final_path.string() + ".partial"));
}

TEST(StagedDir, CommitReplacesAnOlderFolder) {
  const fs::path final_path = fs::temp_directory_path() / "trisense_staged_replace";
  fs::remove_all(final_path);
  fs::create_directories(final_path);
  ASSERT_TRUE(WriteTextFile(final_path / "old.txt", "old").ok());
  Expected<StagedDir> staged = StagedDir::Create(final_path);
  ASSERT_TRUE(staged.ok());
  ASSERT_TRUE(WriteTextFile(staged->path() / "new.txt", "new").ok());
  ASSERT_TRUE(staged->Commit().ok());
  EXPECT_TRUE(fs::exists(final_path / "new.txt"));
  EXPECT_FALSE(fs::exists(final_path / "old.txt"));
  EXPECT_EQ(*ReadTextFile(final_path / "new.txt"), "new");
}

TEST(WriteTextFile, LeavesNoTemporaryBehind) {
  const fs::path dir = fs::temp_directory_path() / "trisense_write_test";
  fs::remove_all(dir);
  ASSERT_TRUE(WriteTextFile(dir / "x.txt", "abc").ok());
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}

TEST(ReadTextFile, MissingFileNamesIt) {
  Expected<std::string> t = ReadTextFile("/nonexistent/trisense.txt");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("/nonexistent/trisense.txt"), std::string::npos);
}

}  // namespace
}  // namespace trisense::core
