#pragma once
// The deck plans of a run (RUN_DIR/map/, made by `trisense map`) on the
// report's run page: the surface mosaic with the GPR slice as a switchable
// layer, the rebar picks, the fused plates and the cart's lanes on top, and
// the plans' scores where the truth scored them.

#include <filesystem>
#include <string>

#include "core/io/status.h"

namespace trisense::eval {

// The section's HTML; the plan images are copied into `report_dir` (as
// plan_surface.png, plan_gpr_slice.png) so the page stands alone. An empty
// string when the run has no map/.
core::Expected<std::string> PlanSection(const std::filesystem::path& run,
                                        const std::filesystem::path& report_dir);

}  // namespace trisense::eval
