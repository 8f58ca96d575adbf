#include "core/gpr/display_chain.h"

#include <cmath>

#include "core/io/csv.h"

namespace trisense::core {

Status DisplayChain::Check() const {
  if (time_zero != "auto" && time_zero != "none") {
    if (time_zero.empty() || time_zero.find_first_not_of("0123456789") != std::string::npos)
      return Status::Error("--time-zero " + time_zero + ": expected auto, none or a sample index");
  }
  if (dewow_ns && (!std::isfinite(*dewow_ns) || *dewow_ns < 0.0))
    return Status::Error("--dewow " + FormatDouble(*dewow_ns) + ": a window in ns, >= 0 (0: off)");
  if (!std::isfinite(tpow) || tpow < 0.0 || tpow > 4.0)
    return Status::Error("--tpow " + FormatDouble(tpow) + ": must be in [0, 4] (0: off)");
  if (!std::isfinite(agc_ns) || agc_ns < 0.0)
    return Status::Error("--agc " + FormatDouble(agc_ns) + ": a window in ns, >= 0 (0: off)");
  return Status::Ok();
}

Expected<Bscan> ProcessForDisplay(const DztFile& file, int channel, const DisplayChain& chain) {
  TS_RETURN_IF_ERROR(chain.Check());
  if (channel < 0 || channel >= static_cast<int>(file.channels.size()))
    return Status::Error("--channel " + std::to_string(channel) + ": the file has " +
                         std::to_string(file.channels.size()) + " channel(s)");
  const DztHeader& h = file.headers[channel];
  Bscan b = ToBscan(file, channel);
  if (b.scans == 0) return Status::Error("no scans to show");
  if (chain.time_zero == "auto") {
    ApplyTimeZero(b, FindTimeZero(b));
  } else if (chain.time_zero != "none") {
    const long sample = std::stol(chain.time_zero);
    if (sample >= b.samples)
      return Status::Error("--time-zero " + chain.time_zero + ": the file has " +
                           std::to_string(b.samples) + " samples per scan");
    ApplyTimeZero(b, static_cast<int>(sample));
  }
  double dewow = chain.dewow_ns.value_or(-1.0);
  if (!chain.dewow_ns) {
    // 1.5 periods of the antenna named in the header ("400MHz"), else 2.5 ns.
    const double ghz = DztAntennaFrequencyGhz(h);
    dewow = ghz > 0.0 ? 1.5 / ghz : 2.5;
  }
  if (dewow > 0.0) Dewow(b, dewow);
  if (chain.background) RemoveBackground(b);
  if (chain.tpow > 0.0) GainTpow(b, chain.tpow);
  if (chain.agc_ns > 0.0) GainAgc(b, chain.agc_ns);
  return b;
}

}  // namespace trisense::core
