// libFuzzer target: the CSV table reader (frames.csv, gpr_scans.csv, ...) and
// its typed cells on arbitrary text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/io/csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const trisense::core::Expected<trisense::core::CsvTable> t =
      trisense::core::CsvTable::Parse(text, "fuzz.csv", {"index"});
  if (!t.ok()) return 0;
  for (std::size_t r = 0; r < t->rows(); ++r) {
    for (const std::string& column : t->header()) {
      (void)t->Double(r, column);
      (void)t->Integer(r, column);
    }
  }
  return 0;
}
