#pragma once
// The processing a radargram is shown with (`trisense radargram`, reports,
// the viewer): time zero, dewow over 1.5 periods of the antenna the header
// names, background removal and a t^1 gain, each step adjustable. One place
// for the policy, so every picture of a DZT agrees.

#include <optional>
#include <string>

#include "core/gpr/processing.h"
#include "core/io/status.h"

namespace trisense::core {

struct DisplayChain {
  std::string time_zero = "auto";  // auto, none, or the sample index of time zero
  std::optional<double> dewow_ns;  // unset: 1.5 periods of the header's antenna; 0: off
  bool background = true;          // subtract the mean trace
  double tpow = 1.0;               // power gain t^p (0: off)
  double agc_ns = 0.0;             // AGC window (0: off)

  // One line naming the option at fault, if any value is out of range.
  Status Check() const;
};

// Channel `channel` of `file`, processed for display; an error names the
// option that does not fit the file.
Expected<Bscan> ProcessForDisplay(const DztFile& file, int channel, const DisplayChain& chain);

}  // namespace trisense::core
