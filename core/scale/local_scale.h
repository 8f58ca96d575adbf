#pragma once
// Local scale rectification (paper eq. 2): between two adjacent leading
// edges (the entering crossings p and p'), the ratio of the encoder's
// distance to the track's length in map units,
//   s = (l_p' - l_p) / (|g_(k1+1) - g*_p| + sum |g_(k+1) - g_k| + |g*_p' - g_k2|),
// rescales the frames between them; frames before the first or after the
// last leading edge take the nearest scale. The track is the GPR origin's
// (what the wheel rolls along), the camera centres follow with it. Scaling
// acts on each frame's step, so the trajectory stays continuous, and each map
// point moves with the frame it was first seen from.

#include <vector>

#include "core/fusion_types/fusion_types.h"

namespace trisense::core {

struct ScaleSegment {
  int p_from = 0, p_to = 0;  // TSSM numbers of the two leading edges
  double scale = 1.0;        // metres per map unit
};

struct LocalScales {
  std::vector<double> per_track;  // scale of each track index's step from the previous one
  std::vector<ScaleSegment> segments;
};

// Needs two leading edges at least; returns empty per_track otherwise.
LocalScales EstimateLocalScales(const std::vector<Tssm>& tssms,
                                const std::vector<Eigen::Vector3d>& gpr_track);

// One scale for the whole track: from the first to the last leading edge.
LocalScales EstimateGlobalScale(const std::vector<Tssm>& tssms,
                                const std::vector<Eigen::Vector3d>& gpr_track);

// Applies per-step scales to the track (camera centres) and to the map points
// (each with the track index it is anchored to, -1 for none).
void ApplyScales(const LocalScales& scales, CameraTrack& track,
                 std::vector<Eigen::Vector3d>& points, const std::vector<int>& anchor);

}  // namespace trisense::core
