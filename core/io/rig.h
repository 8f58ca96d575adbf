#pragma once
// dataset/rig.yaml: the camera-GPR extrinsics as calibration gives them, and
// the catalogue of artificial landmarks (what a crew knows about its plates:
// the top pattern and, optionally, the nominal size; never where they lie).

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/io/status.h"

namespace trisense::core {

struct PlateType {
  double length_m = 0.0;  // nominal side length along the plate's own x axis
  double width_m = 0.0;   // nominal side length across
};

struct LandmarkCatalogue {
  // RGB colours of the top pattern: a checkerboard of these two colours, the
  // first in the cell at the plate's (-u, -v) corner, each cell with a dot of
  // the other colour at its centre.
  std::array<std::array<int, 3>, 2> top_colors_rgb = {{{20, 20, 22}, {200, 28, 34}}};
  // Side of one checker cell, in metres.
  double checker_cell_m = 0.1;
  // Diameter of the dot at each cell's centre, in metres.
  double dot_diameter_m = 0.03;
  // Nominal plate sizes, when the crew wrote them down.
  std::vector<PlateType> plate_types;
};

// The GPR antenna's geometry, as its maker or the crew's calibration gives it
// (`gpr:` in rig.yaml, optional): it sets the footprint that blurs a plate's
// edge in the radargram.
struct GprAntenna {
  double height_m = 0.0;         // antenna above the deck surface
  double tx_rx_offset_m = 0.0;   // transmitter-receiver spacing along the direction of travel
  double center_freq_ghz = 0.0;  // 0: as the DZT header's rh_antname says
};

struct Rig {
  Rigid3d cam_from_gpr;  // T_cam_from_gpr: GPR-frame points into the camera frame
  // 1 sigma of that calibration, as the crew knows it (`T_cam_from_gpr:
  // {sigma_translation_m, sigma_rotation_deg}`, optional; 0: unknown): per
  // axis of the translation, and of the rotation about each axis (radians).
  double cam_from_gpr_sigma_m = 0.0;
  double cam_from_gpr_sigma_rad = 0.0;
  LandmarkCatalogue landmarks;
  // 1 sigma of the wheel's calibrated scale, relative, as the crew knows it
  // from calibrating it (`encoder: {scale_sigma: ...}`, optional; 0: unknown).
  double encoder_scale_sigma = 0.0;
  // 1 sigma of the wheel's random error, which grows with the square root of
  // the travel (slips and skids: `encoder: {walk_sigma_m_per_sqrt_m: ...}`,
  // optional; 0: unknown), metres per square-root metre, as repeated runs
  // over a known distance show it.
  double encoder_walk_sigma_m_per_sqrt_m = 0.0;
  // The same where the cart turns (`encoder: {turn_walk_sigma_m_per_sqrt_m:
  // ...}`, optional; 0: unknown, taken as the straights'): a wheel that
  // scrubs round a tight turn slips more often there.
  double encoder_turn_walk_sigma_m_per_sqrt_m = 0.0;
  std::optional<GprAntenna> gpr_antenna;
};

std::string FormatRig(const Rig& rig);
Expected<Rig> ReadRig(const std::filesystem::path& path);

}  // namespace trisense::core
