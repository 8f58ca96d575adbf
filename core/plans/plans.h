#pragma once
// The deck plans of a fused survey (`trisense map`): from dataset/ and
// fused/ alone (never the truth), RUN_DIR/map/ gets
//   surface.tif, surface.png    the orthomosaic (RGB + alpha: where a frame saw)
//   gpr_slice.tif, gpr_slice.png the GPR plan view at the top mat (NaN: no lane)
//   rebar_picks.csv             lane,scan,l_m,x_m,y_m,depth_m,amplitude
//   plates.csv                  plate,visit,frames,c0_x_m,c0_y_m,...,c3_y_m
//   map.json                    the plan frame P in W, the extent, each plan's
//                               spacing and size, the lanes, the frames' centres
// all in the plan frame P (plan_frame.h), metres.

#include <filesystem>
#include <string>
#include <vector>

#include "core/io/held_images.h"
#include "core/io/status.h"

namespace trisense::core {

struct PlanOptions {
  double px_m = 0.0;         // the surface's pixel spacing; 0: the camera's ground sampling
  double gpr_cell_m = 0.01;  // the GPR plan's cell
};

struct PlansSummary {
  double px_m = 0.0;
  int width = 0, height = 0;  // the surface plan's pixels
  int frames = 0;             // frames in the mosaic
  int lanes = 0;
  int picks = 0;
  double top_mat_depth_m = 0.0;
  bool surface = false;  // false: the dataset holds no images (the warning says so)
  std::vector<std::string> warnings;
};

// The folder is written whole or not at all: `out` is replaced only once
// every file is in place. Camera images in `held` are taken from memory
// instead of their files.
Expected<PlansSummary> MakePlans(const std::filesystem::path& dataset,
                                 const std::filesystem::path& fused,
                                 const std::filesystem::path& out, const PlanOptions& options = {},
                                 const HeldImages* held = nullptr);

// The surface plan's default spacing for a camera `height_m` above the deck
// with focal length `fx_px`: its ground sampling, to the half millimetre.
double DefaultPlanSpacingM(double height_m, double fx_px);

}  // namespace trisense::core
