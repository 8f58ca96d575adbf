// scale: the paper's local scales (eq. 2).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/fusion/stages.h"
#include "core/scale/local_scale.h"

namespace trisense::core {

// scale: the paper's local scales (eq. 2).
Expected<StageOutcome> ScaleStage(FusionRun& r) {
  State& s = r.s;
  const auto t0 = std::chrono::steady_clock::now();
  json segments = json::array();
  for (int pass = 0; pass < 2; ++pass) {
    // The second pass corrects what the first left over (the GPR offset is now metric).
    const LocalScales scales =
        EstimateLocalScales(s.tssms, GprTrack(s.track, s.rig.cam_from_gpr, s.metres_per_unit));
    if (scales.per_track.empty())
      return StageOutcome::Stop("the matched crossings give no local scale");
    ApplyScales(scales, s.track, s.points, s.anchor);
    s.metres_per_unit = 1.0;
    Refresh(s, r.options.correspondence.refresh_max_shift_s);
    if (pass == 0) {
      for (const ScaleSegment& seg : scales.segments)
        segments.push_back(
            {{"p_from", seg.p_from}, {"p_to", seg.p_to}, {"metres_per_unit", seg.scale}});
    }
  }
  r.stages["scale"] = {{"wall_s", Since(t0)}, {"segments", segments}, {"tssms", TssmJson(s.tssms)}};
  return StageOutcome::GoOn();
}

}  // namespace trisense::core
