// libFuzzer target: the TUM trajectory reader on arbitrary text; every pose
// it returns is finite, unit and later than the one before.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/io/tum.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto poses = trisense::core::ParseTum(text, "fuzz.tum");
  if (!poses.ok()) return 0;
  for (std::size_t i = 0; i < poses->size(); ++i) {
    const auto& p = (*poses)[i];
    if (!std::isfinite(p.t_s) || !p.world_from_sensor.translation.allFinite()) std::abort();
    if (std::abs(p.world_from_sensor.rotation.norm() - 1.0) > 1e-9) std::abort();
    if (i > 0 && p.t_s <= (*poses)[i - 1].t_s) std::abort();
  }
  return 0;
}
