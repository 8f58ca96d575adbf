#include "core/io/content_hash.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/io/file_util.h"
#include "tests/test_util.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

TEST(HashText, EveryByteAndTheLengthCount) {
  const std::string a = HashText("trisense");
  EXPECT_EQ(a.rfind("h64:", 0), 0u);
  EXPECT_EQ(a.size(), 4u + 16u);
  EXPECT_EQ(HashText("trisense"), a);
  EXPECT_NE(HashText("trisensf"), a);   // the last byte of a full word
  EXPECT_NE(HashText("trisense!"), a);  // a tail byte
  // Zero bytes at the end change the length, and so the hash.
  EXPECT_NE(HashText(std::string("ab\0", 3)), HashText("ab"));
  EXPECT_NE(HashText(""), HashText(std::string(1, '\0')));
}

TEST(HashFiles, NamesAndBytesInTheOrderGiven) {
  const fs::path dir = testing::TempDir("content_hash");
  ASSERT_TRUE(WriteTextFile(dir / "a.txt", "one").ok());
  ASSERT_TRUE(WriteTextFile(dir / "b.txt", "two").ok());
  const std::string ab = HashFiles(dir, {"a.txt", "b.txt"}).value();
  EXPECT_EQ(HashFiles(dir, {"a.txt", "b.txt"}).value(), ab);
  EXPECT_NE(HashFiles(dir, {"b.txt", "a.txt"}).value(), ab);
  ASSERT_TRUE(WriteTextFile(dir / "b.txt", "tw0").ok());
  EXPECT_NE(HashFiles(dir, {"a.txt", "b.txt"}).value(), ab);
  // The same bytes under another name are another file.
  ASSERT_TRUE(WriteTextFile(dir / "c.txt", "one").ok());
  EXPECT_NE(HashFiles(dir, {"c.txt"}).value(), HashFiles(dir, {"a.txt"}).value());
  const Expected<std::string> missing = HashFiles(dir, {"a.txt", "none.txt"});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("none.txt"), std::string::npos);
}

TEST(FolderHash, EveryFileByName) {
  const fs::path dir = testing::TempDir("folder_hash");
  ASSERT_TRUE(WriteTextFile(dir / "x.csv", "1,2\n").ok());
  const std::string one = FolderHash(dir).value();
  EXPECT_EQ(FolderHash(dir).value(), one);
  ASSERT_TRUE(WriteTextFile(dir / "y.csv", "3\n").ok());
  EXPECT_NE(FolderHash(dir).value(), one);
  fs::remove(dir / "y.csv");
  EXPECT_EQ(FolderHash(dir).value(), one);
}

}  // namespace
}  // namespace trisense::core
