#pragma once
// Scoring a fused run against the simulator's truth (DESIGN.md section 5):
// the paper's end-to-end distance errors over the first pass (eqs. 11, 12),
// the same over the whole survey, the ATE of the georeferenced GPR scans and
// of the camera centres after an SE(3) alignment (no scale), how far the
// fused TSSMs lie from the true crossings, how well frames are synchronised
// to scans, and the fusion's own statistics. Fused TSSMs are paired with the
// true ones by encoder reading; a true TSSM without a partner is missed.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/io/status.h"
#include "core/io/tum.h"

namespace trisense::eval {

// metrics.json for RUN_DIR (with RUN_DIR/fused and RUN_DIR/truth). A failed
// fusion scores status "failed" with its reason and the wheel-only figures.
core::Expected<nlohmann::ordered_json> EvaluateRun(const std::filesystem::path& run_dir);
// The same for a fused folder scored against a truth folder.
core::Expected<nlohmann::ordered_json> Evaluate(const std::filesystem::path& truth_dir,
                                                const std::filesystem::path& fused_dir);

// The centres of `estimate` and `truth` at the same timestamps (to 1 us),
// in estimate order: the pairs an ATE alignment is computed on.
void MatchCentres(const std::vector<core::StampedPose>& estimate,
                  const std::vector<core::StampedPose>& truth, std::vector<Eigen::Vector3d>* a,
                  std::vector<Eigen::Vector3d>* b);

// The fused and true GPR origins of the same scans (fused/gpr_scans.csv and
// truth/gpr_scans.csv, row by row): the pairs of posed scans, which the SE(3)
// alignment of frame W onto the deck frame is computed on (ate_gpr_m,
// tssm_error_mm, the viewer), and, if asked, the pairs of scans without a pose
// of their own (posed 0), scored apart, and the posed scans' 1 sigma (where
// gpr_scans.csv has sigma_m).
core::Status MatchScans(const std::filesystem::path& fused_dir,
                        const std::filesystem::path& truth_dir, std::vector<Eigen::Vector3d>* a,
                        std::vector<Eigen::Vector3d>* b,
                        std::vector<Eigen::Vector3d>* unposed_a = nullptr,
                        std::vector<Eigen::Vector3d>* unposed_b = nullptr,
                        std::vector<double>* sigma = nullptr);

}  // namespace trisense::eval
