// correspondence (with virtual_poses): the TSSMs.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/fusion/stages.h"

namespace trisense::core {

// virtual_poses and correspondence, at the scale the camera height suggests:
// the TSSMs.
Expected<StageOutcome> CorrespondenceStage(FusionRun& r) {
  State& s = r.s;
  auto t0 = std::chrono::steady_clock::now();
  s.metres_per_unit = MetresPerUnitFromHeight(s.track, s.rig.cam_from_gpr, s.plates.frame_deck);
  r.s.crossings = FindCrossings(s.plates, s.track, s.rig.cam_from_gpr, s.metres_per_unit);
  r.stages["virtual_poses"] = {{"wall_s", Since(t0)},
                               {"crossings", r.s.crossings.size()},
                               {"metres_per_unit_from_height", s.metres_per_unit}};
  t0 = std::chrono::steady_clock::now();
  const CorrespondenceResult corr = MatchEvents(
      r.s.events.bars, r.s.crossings, GprTrack(s.track, s.rig.cam_from_gpr, s.metres_per_unit),
      s.metres_per_unit, r.options.correspondence);
  s.tssms = corr.tssms;
  r.stages["correspondence"] = {{"wall_s", Since(t0)},
                                {"bars", corr.bars},
                                {"traversals", corr.traversals},
                                {"matched_plates", corr.matched},
                                {"tssms", s.tssms.size()}};
  // A TSSM whose virtual pose is interpolated across frames without a pose.
  for (const Tssm& t : s.tssms) {
    const int k = t.crossing.k;
    if (k + 1 < static_cast<int>(s.track.frame.size()) &&
        s.track.frame[k + 1] - s.track.frame[k] > 1)
      Warn(r, "TSSM " + std::to_string(t.p) + " lies in a gap of the camera track: " +
                  "no pose from frame " + std::to_string(s.track.frame[k] + 1) + " to frame " +
                  std::to_string(s.track.frame[k + 1] - 1) +
                  "; its virtual pose is interpolated across the gap");
  }
  if (corr.matched < 2)
    return StageOutcome::Stop("fewer than two plate crossings matched between camera and GPR");
  return StageOutcome::GoOn();
}

}  // namespace trisense::core
