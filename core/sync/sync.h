#pragma once
// Synchronisation (paper eqs. 3-5): each camera frame gets an encoder reading
// by distance matching. With the scale rectified, the GPR origin's track
// length from the first virtual pose,
//   d_0(k) = |g_(k0+1) - g*_1| + sum_(k0+1)^(k-1) |g_(k+1) - g_k|,
// plus the encoder reading there, is the frame's encoder reading:
//   l_(j_k) = l_0 + kappa d_0(k),   j_k = l_(j_k) * scans_per_m (a fractional scan).
// kappa is the encoder's scale, encoder metres per metre of the track: 1 while
// the track is in the encoder's metres (the local-scale stage puts it there),
// the estimate once eq. (10) has made the track metric by the plate size.

#include <vector>

#include "core/fusion_types/fusion_types.h"

namespace trisense::core {

FrameSync SyncFrames(const std::vector<Tssm>& tssms, const std::vector<Eigen::Vector3d>& gpr_track,
                     double scans_per_m, double kappa = 1.0);

}  // namespace trisense::core
