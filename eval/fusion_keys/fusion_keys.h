#pragma once
// A scenario's `fusion:` block applied to the core's fusion options: sim
// carries the keys as given, the core checks them. Every command that loads
// a scenario for a fusion (run, montecarlo, a study's cells) goes through
// LoadFusionScenario, so a bad fusion key fails before anything is simulated.

#include <string>
#include <vector>

#include "core/fusion/fusion_options.h"
#include "core/io/status.h"
#include "sim/scenario/scenario.h"

namespace trisense::eval {

// The options the scenario's fusion keys give; the error names the key and
// where it was set ("file:line: fusion.KEY: ..." or "--set ...: fusion.KEY: ...").
core::Expected<core::FusionOptions> FusionOptionsOf(const sim::Scenario& scenario);

// sim::LoadScenario, with its fusion keys checked as well.
core::Expected<sim::Scenario> LoadFusionScenario(const std::string& path,
                                                 const std::vector<sim::Override>& overrides);

}  // namespace trisense::eval
