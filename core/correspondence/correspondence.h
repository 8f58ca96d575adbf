#pragma once
// Correspondence (paper IV-B): the GPR's plate bars matched to the camera's
// plate traversals (an entering crossing and the next leaving crossing of the
// same plate), in travel order. Both sequences run in the same order, so the
// match is an alignment: dynamic programming over the two sequences, where a
// pair costs the mismatch of its lengths (the bar's encoder length against
// the traversal's track length at the scale estimate) and of its distance from
// the previous pair, and leaving out a bar or a traversal costs a fixed
// amount, so one missed or spurious event per pass does not shift the rest.

#include <vector>

#include "core/fusion_types/fusion_types.h"
#include "core/gpr_events/gpr_events.h"
#include "core/io/option_keys.h"

namespace trisense::core {

struct CorrespondenceOptions {
  double skip_cost = 0.5;         // for leaving a bar or a traversal unmatched
  double max_length_error = 0.3;  // a pair whose lengths differ more (relative) is not a match
  double max_step_error = 0.3;    // nor one whose distance from the previous pair differs more
  // After the poses change, a TSSM takes the crossing of its plate edge
  // nearest in time, if within this much of its own.
  double refresh_max_shift_s = 1.0;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"skip_cost", "", "cost of leaving a bar or a traversal unmatched", 0.0, 100}, o.skip_cost);
    v({"max_length_error", "", "largest relative length mismatch of a pair", 0.01, 10},
      o.max_length_error);
    v({"max_step_error", "", "largest relative mismatch of the step from the previous pair", 0.01,
       10},
      o.max_step_error);
    v({"refresh_max_shift_s", "s",
       "a TSSM re-found on the refined track moves to its edge's crossing within this time", 0.0,
       100},
      o.refresh_max_shift_s);
  }
  Status Check() const { return CheckOptions(*this); }
};

struct CorrespondenceResult {
  std::vector<Tssm> tssms;
  int bars = 0, traversals = 0, matched = 0;
};

CorrespondenceResult MatchEvents(const std::vector<PlateBar>& bars,
                                 const std::vector<Crossing>& crossings,
                                 const std::vector<Eigen::Vector3d>& gpr_track,
                                 double metres_per_unit, const CorrespondenceOptions& options = {});

}  // namespace trisense::core
