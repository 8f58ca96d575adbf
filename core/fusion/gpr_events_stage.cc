// gpr_events: the plate bars in the radargram.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/fusion/fused_outputs.h"
#include "core/fusion/stages.h"

namespace trisense::core {

namespace {

// The bars' edge offset from the antenna's footprint: rig.yaml's antenna
// geometry, the DZT header's frequency (or rig.yaml's) and permittivity.
// Without them the half-energy ends are taken as the edges, and said.
double EdgeOffset(FusionRun& r, nlohmann::json* out) {
  const DztHeader& h = r.dzt.headers[0];
  const std::optional<GprAntenna>& antenna = r.s.rig.gpr_antenna;
  const double freq = antenna && antenna->center_freq_ghz > 0.0 ? antenna->center_freq_ghz
                                                                : DztAntennaFrequencyGhz(h);
  if (!antenna || !(freq > 0.0) || !(h.rhf_epsr >= 1.0)) {
    Warn(r, std::string("GPR bar edges uncorrected for the antenna's footprint: ") +
                (!antenna     ? "rig.yaml has no gpr: antenna geometry"
                 : freq > 0.0 ? "the DZT header's rhf_epsr is below 1"
                              : "no centre frequency in rig.yaml gpr.center_freq_ghz or the DZT "
                                "header's antenna name '" +
                                    h.rh_antname + "'"));
    (*out)["edge_offset_m"] = 0.0;
    return 0.0;
  }
  const AntennaFootprint footprint{freq, h.rhf_epsr, antenna->height_m, antenna->tx_rx_offset_m};
  const double offset = BarEdgeOffsetM(footprint);
  (*out)["edge_offset_m"] = offset;
  (*out)["footprint"] = {{"center_freq_ghz", freq},
                         {"eps_r", footprint.eps_r},
                         {"antenna_height_m", footprint.height_m},
                         {"tx_rx_offset_m", footprint.tx_rx_offset_m}};
  return offset;
}

}  // namespace

Expected<StageOutcome> GprEventsStage(FusionRun& r) {
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json edges;
  const double edge_offset = EdgeOffset(r, &edges);
  Expected<GprEvents> events = DetectPlateBars(r.dzt, r.options.gpr_events, edge_offset);
  if (!events.ok())
    return Status::Error((r.dataset / "gpr" / "line.dzt").string() + ": " +
                         events.status().message());
  r.s.events = std::move(*events);
  r.stages["gpr_events"] = {{"wall_s", Since(t0)},
                            {"bars", r.s.events.bars.size()},
                            {"time_zero_sample", r.s.events.time_zero_sample}};
  r.stages["gpr_events"].update(edges);
  TS_RETURN_IF_ERROR(WriteGprBars(r.fused / "gpr_bars.csv", r.s.events.bars));
  if (r.s.events.bars.empty()) return StageOutcome::Stop("no plate bars found in the radargram");
  return StageOutcome::GoOn();
}

}  // namespace trisense::core
