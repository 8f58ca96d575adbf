// georef: every scan posed in W, with its 1 sigma, and the fused files.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <cstdio>

#include "core/fusion/fused_outputs.h"
#include "core/fusion/stages.h"
#include "core/fusion/uncertainty.h"
#include "core/georef/georef.h"
#include "core/gpr/display_chain.h"

namespace trisense::core {

// georef: every scan posed in W, and the fused files.
Expected<StageOutcome> GeorefStage(FusionRun& r) {
  const State& s = r.s;
  const UncertaintyModel uncertainty = Uncertainty(r);
  std::vector<double> tssm_sigma;
  for (const Tssm& t : s.tssms) {
    tssm_sigma.push_back(t.p == s.tssms.front().p ? uncertainty.OriginSigma()
                                                  : uncertainty.RelativeSigma(t.crossing.gpr));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<GeorefScan> scans =
      Georeference(r.dzt.scans(), r.scans_per_m, s.track, r.s.sync, s.rig.cam_from_gpr);
  const auto unposed = static_cast<size_t>(
      std::count_if(scans.begin(), scans.end(), [](const GeorefScan& g) { return !g.posed; }));
  r.stages["georef"] = {{"wall_s", Since(t0)}, {"scans", scans.size()}, {"scans_unposed", unposed}};
  if (unposed > scans.size() / 100)
    Warn(r, std::to_string(unposed) + " of " + std::to_string(scans.size()) +
                " GPR scans have no camera pose of their own (before the first or after "
                "the last posed frame, or across frames without a pose); gpr_scans.csv "
                "marks them posed 0");
  TS_RETURN_IF_ERROR(WriteCameraTrajectory(r.fused / "camera_trajectory.tum", s.track));
  std::vector<double> scan_sigma;
  for (const GeorefScan& g : scans)
    scan_sigma.push_back(uncertainty.RelativeSigma(g.world_from_gpr.translation));
  TS_RETURN_IF_ERROR(WriteGprScans(r.fused / "gpr_scans.csv", scans, scan_sigma));
  TS_RETURN_IF_ERROR(WriteTssms(r.fused / "tssm.csv", s.tssms, s.track, tssm_sigma));
  const std::vector<PointQuality> quality =
      AssessPoints(s.points, s.vo, s.track, s.track_of_frame, s.camera, r.options.export_map);
  std::vector<char> trusted(quality.size(), 0);
  size_t mapped = 0, exported = 0;
  for (size_t i = 0; i < quality.size(); ++i) {
    trusted[i] = quality[i].trusted;
    mapped += s.points[i].allFinite();
    exported += quality[i].trusted;
  }
  r.stages["georef"]["map_points"] = mapped;
  r.stages["georef"]["map_points_exported"] = exported;
  TS_RETURN_IF_ERROR(WriteLandmarksPly(r.fused / "landmarks.ply", s.points, trusted, s.plates));
  TS_RETURN_IF_ERROR(WriteTrajectoryPly(r.fused / "trajectory.ply", s.track, scans));
  {
    std::vector<char> has;
    const std::vector<Rigid3d> poses = FramePoses(s, &has);
    std::vector<double> frame_t;
    for (const FrameResult& f : s.vo.frames) frame_t.push_back(f.t_s);
    TS_RETURN_IF_ERROR(WritePlates(r.fused / "plates.csv", s.plates, poses, has, frame_t));
  }
  Expected<Bscan> radargram = ProcessForDisplay(r.dzt, 0, DisplayChain());
  if (!radargram.ok()) return radargram.status();
  TS_RETURN_IF_ERROR(WriteGprCurtainPly(r.fused / "gpr_curtain.ply", scans, *radargram,
                                        r.dzt.headers[0].rhf_epsr, s.plates.deck_normal));
  r.report["encoder_scale"] = r.s.kappa;
  r.report["frame_scans"] = r.s.sync.scan;
  r.report["frame_index"] = s.track.frame;
  return StageOutcome::GoOn();
}

}  // namespace trisense::core
