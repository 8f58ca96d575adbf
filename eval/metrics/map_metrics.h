#pragma once
// The fused map against the truth, in the deck frame (DESIGN.md section 5,
// "The map"): the exported map points' distance from the true deck surface,
// each plate's fused centre and yaw, and one plate seen on two passes (each
// pass's view of it against the other's). The fused map is carried into
// the deck frame by `deck_from_w`, the alignment of the georeferenced scans.

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/geometry/alignment.h"
#include "core/io/status.h"

namespace trisense::eval {

// Points farther than this from the true surface count in map_points_beyond_5cm.
inline constexpr double kMapPointFarM = 0.05;

core::Expected<nlohmann::ordered_json> MapErrors(const std::filesystem::path& truth_dir,
                                                 const std::filesystem::path& fused_dir,
                                                 const nlohmann::ordered_json& truth,
                                                 const core::Sim3d& deck_from_w);

}  // namespace trisense::eval
