// libFuzzer target: the scenario loader on arbitrary YAML text. A scenario
// it accepts formats and loads back to the same text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sim/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const trisense::core::Expected<trisense::sim::Scenario> s =
      trisense::sim::LoadScenarioText(text, "fuzz.yaml", {});
  if (!s.ok()) return 0;
  const std::string formatted = trisense::sim::FormatScenario(*s);
  const trisense::core::Expected<trisense::sim::Scenario> back =
      trisense::sim::LoadScenarioText(formatted, "back.yaml", {});
  if (!back.ok() || trisense::sim::FormatScenario(*back) != formatted) std::abort();
  return 0;
}
