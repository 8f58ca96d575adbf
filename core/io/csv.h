#pragma once
// Comma-separated tables with a header row: the CSV files of the dataset,
// truth and fused folders. Errors name the file, line and column.

#include <filesystem>
#include <string>
#include <vector>

#include "core/io/status.h"

namespace trisense::core {

class CsvTable {
 public:
  // Reads a table and checks that every column in `required` is in its header.
  static Expected<CsvTable> Read(const std::filesystem::path& path,
                                 const std::vector<std::string>& required = {});
  // The same from text; `name` labels errors.
  static Expected<CsvTable> Parse(const std::string& text, const std::string& name,
                                  const std::vector<std::string>& required = {});

  size_t rows() const { return cells_.size(); }
  const std::vector<std::string>& header() const { return header_; }
  // Column index of `name`, or -1.
  int Column(const std::string& name) const;

  const std::string& Cell(size_t row, int column) const { return cells_[row][column]; }
  Expected<double> Double(size_t row, const std::string& column) const;
  Expected<long long> Integer(size_t row, const std::string& column) const;
  Expected<std::string> String(size_t row, const std::string& column) const;

 private:
  std::string Where(size_t row, const std::string& column) const;
  std::string path_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<int> line_of_row_;
};

// Builds CSV text; numbers are written with enough digits to round-trip.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header);
  CsvWriter& Add(double value);
  CsvWriter& Add(long long value);
  CsvWriter& Add(int value) { return Add(static_cast<long long>(value)); }
  CsvWriter& Add(size_t value) { return Add(static_cast<long long>(value)); }
  CsvWriter& Add(const std::string& value);
  // Ends the current row (checks it has one value per column).
  void EndRow();
  const std::string& text() const { return text_; }

 private:
  void Separator();
  size_t columns_;
  size_t in_row_ = 0;
  std::string text_;
};

// Shortest decimal text that reads back as the same double.
std::string FormatDouble(double value);

}  // namespace trisense::core
