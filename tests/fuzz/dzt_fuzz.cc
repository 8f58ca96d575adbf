// libFuzzer target: the GSSI DZT parser on arbitrary bytes. It returns a
// file or an error, never crashes, and what it returns is self-consistent.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/io/dzt.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  const trisense::core::Expected<trisense::core::DztFile> f =
      trisense::core::ParseDzt(bytes, "fuzz.dzt");
  if (!f.ok()) return 0;
  for (const trisense::core::Radargram& r : f->channels) {
    if (r.data.size() != static_cast<std::size_t>(r.samples) * r.scans) std::abort();
  }
  // A parsed file encodes again (the writer's own checks hold).
  (void)trisense::core::EncodeDzt(*f);
  return 0;
}
