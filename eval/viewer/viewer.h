#pragma once
// `trisense view RUN`: RUN/viewer/, an offline page (index.html, working from
// file://) that shows a run in three synchronised views, as the paper's own
// software does (its section III-B): the camera frame with what the fusion
// found in it, the processed radargram with the current scan, and a 3D world
// of camera and GPR poses, map points, plates and the radargram as a curtain
// under the GPR track, with the truth beside the estimate when the run has
// one. Below them, the deck plans when the run has them (`trisense map`): the
// surface mosaic with the GPR slice as a switchable layer, the rebar picks,
// the plates and the cart's lanes; a click on the plan goes to the nearest
// frame. Frames and their overlays load on demand, so long surveys stay quick.
// Also writes viewer/world.png, the world view rendered headless (OSMesa).

#include <filesystem>

#include "core/io/status.h"

namespace trisense::eval {

struct ViewerSummary {
  int frames = 0;
  int scans = 0;
  bool images = false;  // the run kept its camera images
  bool truth = false;   // the truth is shown beside the estimate
  bool plans = false;   // the deck plans (RUN_DIR/map/) are shown
};

core::Expected<ViewerSummary> WriteViewer(const std::filesystem::path& run_dir);

}  // namespace trisense::eval
