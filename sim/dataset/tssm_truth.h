#pragma once
// The true three-sensor synchronisation moments: every crossing of a plate
// edge by the GPR origin's ground track, in travel order, with the time, the
// position, the true path length and the encoder reading at the crossing.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/encoder/encoder_model.h"
#include "sim/trajectory/cart_motion.h"
#include "sim/world/world.h"

namespace trisense::sim {

struct TrueCrossing {
  int p = 0;  // 1-based index in travel order
  int plate = 0;
  int side = 0;      // the plate's edge from top corner `side` to corner `side + 1`
  int pass = 0;      // straight pass the crossing lies on
  double t_s = 0.0;  // camera clock
  Eigen::Vector3d xyz_m = Eigen::Vector3d::Zero();
  double s_m = 0.0;       // true path length
  double l_m = 0.0;       // encoder reading
  bool entering = false;  // true when the track enters the plate here
  // Path length of the traversal this crossing opens or closes (from entering
  // the plate to leaving it); 0 for a crossing without a partner (the survey
  // starts or ends on the plate).
  double traversal_m = 0.0;
};

std::vector<TrueCrossing> FindCrossings(const World& world, const CartMotion& motion,
                                        const EncoderModel& encoder);

// The span of the paper's Table I: the first and the last crossing of the
// first pass that belong to a traversal of at least kMinSpanTraversalM;
// nullopt when that pass has fewer than two. A shorter traversal is the track
// clipping a plate's corner or side: its GPR bar is shorter than the core's
// bar detector accepts (gpr_events' min_bar_m, 0.10 m), so no fusion can
// make a TSSM of it; it stays in tssm.csv (a missed TSSM when unmatched) but
// never ends the span.
inline constexpr double kMinSpanTraversalM = 0.15;
struct CrossingSpan {
  const TrueCrossing* first = nullptr;
  const TrueCrossing* last = nullptr;
};
std::optional<CrossingSpan> FirstPassSpan(const std::vector<TrueCrossing>& crossings);

// `edge` column of truth/tssm.csv: plate * 4 + side.
inline int EdgeId(const TrueCrossing& c) { return c.plate * 4 + c.side; }

}  // namespace trisense::sim
