// plausibility: the fused track against the encoder.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <cstdio>

#include "core/fusion/stages.h"
#include "core/fusion/uncertainty.h"

namespace trisense::core {

// plausibility: the fused track against the encoder between consecutive
// TSSMs. The encoder errs over a segment by its scale error and a few slips
// (rig.yaml's walk sigma says how many); a track that disagrees by far more
// has lost its scale or its shape (a VO
// that jumped across a gap, a crossing matched to the wrong bar), and the
// run fails saying where, rather than report a distance no one should trust.
// The encoder is compared with the fused path's length (the arc the wheel
// ran), never with a straight line: a weaving cart runs further than the
// chord. Between the two edges of one plate the cart runs forward, so there
// the track must not fold back (a track folded back keeps its length): its
// progress along the chord from edge to edge may fall back by no more than
// the tolerance. The fused files stay for inspection.
namespace {

// How far the track between two crossings falls back along the direction
// it entered in: the largest drop of its progress from the furthest it had
// come (a weaving cart's heading stays well within 90 degrees of it).
double FoldBack(const std::vector<Eigen::Vector3d>& gpr, const Crossing& a, const Crossing& b) {
  if (a.k + 1 >= static_cast<int>(gpr.size())) return 0.0;
  const Eigen::Vector3d entry = gpr[a.k + 1] - gpr[a.k];
  if (entry.norm() <= 0.0) return 0.0;
  const Eigen::Vector3d u = entry.normalized();
  double furthest = 0.0, back = 0.0;
  const auto visit = [&](const Eigen::Vector3d& p) {
    const double along = (p - a.gpr).dot(u);
    furthest = std::max(furthest, along);
    back = std::max(back, furthest - along);
  };
  for (int k = a.k + 1; k <= b.k && k < static_cast<int>(gpr.size()); ++k) visit(gpr[k]);
  visit(b.gpr);
  return back;
}

}  // namespace

Expected<StageOutcome> PlausibilityStage(FusionRun& r) {
  const State& s = r.s;
  const FusionOptions& o = r.options;
  const std::vector<Eigen::Vector3d> gpr = GprTrack(s.track, s.rig.cam_from_gpr, 1.0);
  json segments = json::array();
  std::string reason;
  double worst = 0.0;
  const double edge_m = EdgeSigma(r);
  const auto check = [&](const Tssm& a, const Tssm& b, double turn_m, double fused_m,
                         const char* what) {
    const double encoder_m = b.l_m - a.l_m;
    const double off = std::abs(fused_m - encoder_m);
    const double noise_m = std::sqrt(2.0 * edge_m * edge_m +
                                     EncoderWalkVariance(s.rig.encoder_walk_sigma_m_per_sqrt_m,
                                                         s.rig.encoder_turn_walk_sigma_m_per_sqrt_m,
                                                         encoder_m, turn_m));
    worst = std::max(worst, off / std::max(encoder_m, o.plausibility.min_tolerance_m));
    if (off <=
            std::max({o.plausibility.min_tolerance_m, o.plausibility.max_disagreement * encoder_m,
                      o.plausibility.encoder_sigmas * noise_m}) ||
        !reason.empty())
      return;
    char text[200];
    std::snprintf(text, sizeof text,
                  "the fused track and the encoder disagree between TSSMs %d and %d: %.3f m %s, "
                  "%.3f m of encoder",
                  a.p, b.p, fused_m, what, encoder_m);
    reason = text;
  };
  for (size_t i = 1; i < s.tssms.size(); ++i) {
    const Tssm& a = s.tssms[i - 1];
    const Tssm& b = s.tssms[i];
    // The encoder counts kappa of its metres for each metre of track.
    const double track_m = r.s.kappa * TrackLength(gpr, a.crossing.k, a.crossing.fraction,
                                                   b.crossing.k, b.crossing.fraction);
    const double turn_m = i < r.s.turn_m.size() ? r.s.turn_m[i] : 0.0;
    check(a, b, turn_m, track_m, "of track");
    json segment = {{"p_from", a.p},
                    {"p_to", b.p},
                    {"track_m", track_m},
                    {"encoder_m", b.l_m - a.l_m},
                    {"encoder_in_turns_m", turn_m}};
    if (a.crossing.plate == b.crossing.plate && a.crossing.entering && !b.crossing.entering) {
      const double back_m = r.s.kappa * FoldBack(gpr, a.crossing, b.crossing);
      segment["straight_m"] = r.s.kappa * (b.crossing.gpr - a.crossing.gpr).norm();
      segment["fold_back_m"] = back_m;
      if (back_m > o.plausibility.min_tolerance_m && reason.empty()) {
        char text[200];
        std::snprintf(text, sizeof text,
                      "the fused track folds back by %.3f m across the plate between TSSMs %d "
                      "and %d (%.3f m of track, %.3f m of encoder)",
                      back_m, a.p, b.p, track_m, b.l_m - a.l_m);
        reason = text;
      }
    }
    segments.push_back(segment);
  }
  r.stages["plausibility"] = {{"segments", segments}, {"worst_disagreement", worst}};
  return reason.empty() ? StageOutcome::GoOn() : StageOutcome::Stop(reason);
}

}  // namespace trisense::core
