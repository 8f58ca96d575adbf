#include "core/io/csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <limits>

#include "core/io/file_util.h"

namespace trisense::core {
namespace {

std::filesystem::path TempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("trisense_csv_test_" + name);
}

TEST(Csv, WriterOutputReadsBackExactly) {
  CsvWriter w({"j", "l_m", "name"});
  const double tricky = 0.1 + 0.2;
  w.Add(3).Add(tricky).Add(std::string("a"));
  w.EndRow();
  w.Add(-7).Add(1e-300).Add(std::string("b"));
  w.EndRow();
  const auto path = TempFile("roundtrip.csv");
  ASSERT_TRUE(WriteTextFile(path, w.text()).ok());
  Expected<CsvTable> t = CsvTable::Read(path, {"j", "l_m"});
  ASSERT_TRUE(t.ok()) << t.status().message();
  ASSERT_EQ(t->rows(), 2u);
  EXPECT_EQ(*t->Integer(0, "j"), 3);
  EXPECT_EQ(*t->Double(0, "l_m"), tricky);  // bit-exact through the text
  EXPECT_EQ(*t->Double(1, "l_m"), 1e-300);
  EXPECT_EQ(*t->String(1, "name"), "b");
}

TEST(Csv, MissingColumnNamesFileAndColumn) {
  const auto path = TempFile("missing.csv");
  ASSERT_TRUE(WriteTextFile(path, "a,b\n1,2\n").ok());
  Expected<CsvTable> t = CsvTable::Read(path, {"a", "c"});
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find(path.string()), std::string::npos);
  EXPECT_NE(t.status().message().find("'c'"), std::string::npos);
}

TEST(Csv, BadNumberNamesLineAndColumn) {
  const auto path = TempFile("bad.csv");
  ASSERT_TRUE(WriteTextFile(path, "a,b\n1,2\n3,x4\n").ok());
  Expected<CsvTable> t = CsvTable::Read(path);
  ASSERT_TRUE(t.ok());
  Expected<double> v = t->Double(1, "b");
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.status().message().find(":3: column 'b'"), std::string::npos) << v.status().message();
}

TEST(Csv, RaggedRowIsAnError) {
  const auto path = TempFile("ragged.csv");
  ASSERT_TRUE(WriteTextFile(path, "a,b\n1,2\n3\n").ok());
  Expected<CsvTable> t = CsvTable::Read(path);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find(":3:"), std::string::npos);
}

TEST(Csv, FormatDoubleRoundTripsExtremes) {
  for (double v : {0.0, -0.0, 1.0 / 3.0, std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min()}) {
    const std::string text = FormatDouble(v);
    double back = 1.0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(back, v) << text;
  }
}

}  // namespace
}  // namespace trisense::core
