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
};

std::vector<TrueCrossing> FindCrossings(const World& world, const CartMotion& motion,
                                        const EncoderModel& encoder);

// The span of the paper's Table I: the first and the last crossing of the
// first pass; nullopt when that pass crosses fewer than two edges.
struct CrossingSpan {
  const TrueCrossing* first = nullptr;
  const TrueCrossing* last = nullptr;
};
std::optional<CrossingSpan> FirstPassSpan(const std::vector<TrueCrossing>& crossings);

// `edge` column of truth/tssm.csv: plate * 4 + side.
inline int EdgeId(const TrueCrossing& c) { return c.plate * 4 + c.side; }

}  // namespace trisense::sim
