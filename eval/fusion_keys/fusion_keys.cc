#include "eval/fusion_keys/fusion_keys.h"

namespace trisense::eval {

core::Expected<core::FusionOptions> FusionOptionsOf(const sim::Scenario& scenario) {
  core::FusionOptions options;
  for (const sim::FusionSetting& f : scenario.fusion.settings) {
    const core::Status set = core::SetFusionKey(&options, f.key, f.value);
    if (!set.ok()) {
      // The core names the key; say where it came from instead.
      const std::string message = set.message();
      const std::string detail =
          message.rfind(f.key, 0) == 0 ? message.substr(f.key.size()) : ": " + message;
      std::string detail_here = detail;
      const std::string hint = "(did you mean '";
      if (const size_t at = detail_here.find(hint); at != std::string::npos)
        detail_here.insert(at + hint.size(), "fusion.");
      return core::Status::Error(f.where + detail_here);
    }
  }
  const core::Status checked = options.Check();
  if (!checked.ok()) return core::Status::Error("fusion." + checked.message());
  return options;
}

core::Expected<sim::Scenario> LoadFusionScenario(const std::string& path,
                                                 const std::vector<sim::Override>& overrides) {
  core::Expected<sim::Scenario> scenario = sim::LoadScenario(path, overrides);
  if (!scenario.ok()) return scenario;
  const core::Expected<core::FusionOptions> options = FusionOptionsOf(*scenario);
  if (!options.ok()) return options.status();
  return scenario;
}

}  // namespace trisense::eval
