#include "core/io/csv.h"

#include <cmath>

#include <charconv>
#include <cstdio>
#include <sstream>

#include "core/io/file_util.h"

namespace trisense::core {

namespace {

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell.push_back(c);
    }
  }
  out.push_back(cell);
  return out;
}

}  // namespace

Expected<CsvTable> CsvTable::Read(const std::filesystem::path& path,
                                  const std::vector<std::string>& required) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  return Parse(*text, path.string(), required);
}

Expected<CsvTable> CsvTable::Parse(const std::string& text, const std::string& name,
                                   const std::vector<std::string>& required) {
  CsvTable table;
  table.path_ = name;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    if (table.header_.empty()) {
      table.header_ = SplitLine(line);
      continue;
    }
    std::vector<std::string> cells = SplitLine(line);
    if (cells.size() != table.header_.size()) {
      return Status::Error(table.path_ + ":" + std::to_string(line_no) + ": expected " +
                           std::to_string(table.header_.size()) + " columns, found " +
                           std::to_string(cells.size()));
    }
    table.cells_.push_back(std::move(cells));
    table.line_of_row_.push_back(line_no);
  }
  if (table.header_.empty()) return Status::Error(table.path_ + ": empty file, no header");
  for (const std::string& name : required) {
    if (table.Column(name) < 0) {
      return Status::Error(table.path_ + ":1: missing column '" + name + "'");
    }
  }
  return table;
}

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string CsvTable::Where(size_t row, const std::string& column) const {
  return path_ + ":" + std::to_string(line_of_row_[row]) + ": column '" + column + "'";
}

Expected<std::string> CsvTable::String(size_t row, const std::string& column) const {
  const int c = Column(column);
  if (c < 0) return Status::Error(path_ + ":1: missing column '" + column + "'");
  return cells_[row][c];
}

Expected<double> CsvTable::Double(size_t row, const std::string& column) const {
  Expected<std::string> cell = String(row, column);
  if (!cell.ok()) return cell.status();
  const std::string& s = *cell;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) {
    return Status::Error(Where(row, column) + ": not a number: '" + s + "'");
  }
  if (!std::isfinite(value))
    return Status::Error(Where(row, column) + ": not a finite number: '" + s + "'");
  return value;
}

Expected<long long> CsvTable::Integer(size_t row, const std::string& column) const {
  Expected<std::string> cell = String(row, column);
  if (!cell.ok()) return cell.status();
  const std::string& s = *cell;
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) {
    return Status::Error(Where(row, column) + ": not an integer: '" + s + "'");
  }
  return value;
}

CsvWriter::CsvWriter(const std::vector<std::string>& header) : columns_(header.size()) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (i) text_ += ',';
    text_ += header[i];
  }
  text_ += '\n';
}

void CsvWriter::Separator() {
  if (in_row_++) text_ += ',';
}

CsvWriter& CsvWriter::Add(double value) {
  Separator();
  text_ += FormatDouble(value);
  return *this;
}

CsvWriter& CsvWriter::Add(long long value) {
  Separator();
  text_ += std::to_string(value);
  return *this;
}

CsvWriter& CsvWriter::Add(const std::string& value) {
  Separator();
  text_ += value;
  return *this;
}

void CsvWriter::EndRow() {
  TS_CHECK(in_row_ == columns_) << "row has " << in_row_ << " values for " << columns_
                                << " columns";
  text_ += '\n';
  in_row_ = 0;
}

std::string FormatDouble(double value) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  TS_CHECK(ec == std::errc());
  return std::string(buf, ptr);
}

}  // namespace trisense::core
