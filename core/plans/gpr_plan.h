#pragma once
// The GPR's plan view and its rebar picks. The radargram is processed as it
// is shown (display chain), cut into lanes (the runs of scans travelling
// along the plan's x, either way), and each lane's B-scan is migrated by
// Kirchhoff summation along the diffraction hyperbolas of the bench's own
// travel-time model, t(dx, z) = 2 h / c + 2 sqrt(z^2 + dx^2) / v
// (v = c / sqrt(eps_r), h the antenna's height), so a bar's hyperbola
// collapses to a point at its top. The top mat's depth is where the
// migrated energy peaks in 3-15 cm; the plan view is the energy in a window
// around it, gridded at each scan's fused position over the antenna's
// footprint (no data where no lane passed); the picks are the energy's
// peaks along each lane at that depth.

#include <vector>

#include <Eigen/Core>

#include "core/fusion/fused_outputs.h"
#include "core/gpr/processing.h"
#include "core/plans/plan_frame.h"

namespace trisense::core {

struct GprPlanOptions {
  double max_depth_m = 0.25;  // migrated to this depth
  double depth_step_m = 0.0025;
  double aperture_m = 0.25;       // half the migration's aperture
  double trace_step_m = 0.005;    // the lanes' traces resampled along track
  double mat_window_m = 0.015;    // half the window around the top mat
  double footprint_half_m = 0.1;  // a scan paints this far either side of its lane
  double min_pick_spacing_m = 0.06;
  double pick_sigmas = 4.0;  // a pick stands this many robust sigmas above its lane
  // and at this share of the median amplitude of the lane's peaks within
  // pick_floor_window_m: a side lobe between two bars stands at about half
  // a bar, a bar near its neighbours' strength
  double pick_floor = 0.6;
  double pick_floor_window_m = 1.0;
  double lane_end_m = 0.1;  // no pick this near a lane's ends (the aperture is cut short)
};

struct RebarPick {
  int lane = 0;
  int scan = 0;                                  // the scan nearest it
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // plan frame, metres
  double depth_m = 0.0;
  double amplitude = 0.0;
};

struct Lane {
  int first_scan = 0, last_scan = 0;  // the radargram's scans j it runs between
  double direction = 1.0;             // +1 along +x, -1 along -x
};

struct GprPlan {
  double top_mat_depth_m = 0.0;
  std::vector<Lane> lanes;
  std::vector<RebarPick> picks;
  // The plan view: cells of `cell_m` over `extent`, row 0 at +y; NaN where
  // no lane passed.
  PlanExtent extent;
  double cell_m = 0.01;
  int width = 0, height = 0;
  std::vector<float> energy;
};

// `scans`: fused/gpr_scans.csv; `b`: the radargram, processed for display
// (time zero at its first sample); `exclude`: plan regions (the plates'
// outlines) where no pick is made.
GprPlan MakeGprPlan(const Bscan& b, const std::vector<FusedScan>& scans, const PlanFrame& plan,
                    double eps_r, double antenna_height_m, const PlanExtent& extent, double cell_m,
                    const std::vector<std::vector<Eigen::Vector2d>>& exclude,
                    const GprPlanOptions& options = {});

}  // namespace trisense::core
