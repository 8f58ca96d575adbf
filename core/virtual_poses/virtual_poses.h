#pragma once
// Virtual poses (paper eq. 1 and eq. 3): the moments between two frames when
// the GPR origin crosses a plate edge. The GPR origin of each frame is the
// camera pose applied to T_cam_from_gpr as a full rigid transform (eq. 3
// writes it as t' = R_ex t + t_ex); the origin's track between frames k and
// k + 1 is the line L_t: p2 + s d2 with p2 = g_k, d2 = g_(k+1) - g_k, and
// the crossing of edge L_1: p1 + t d1 is the point of L_t closest to it:
//   g* = p2 + ((p1 - p2) . n1) / (d2 . n1) d2,   n1 = d1 x (d1 x d2).
// The virtual camera pose is interpolated at the same fraction.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/fusion_types/fusion_types.h"
#include "core/geometry/rigid3.h"
#include "core/image_edges/plate_edges.h"

namespace trisense::core {

// Eq. (1): the fraction s along segment p2 + s d2 closest to line p1 + t d1
// (nullopt for parallel lines), and the point.
struct SkewLineClosest {
  double s = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};
std::optional<SkewLineClosest> ClosestOnSegmentLine(const Eigen::Vector3d& p1,
                                                    const Eigen::Vector3d& d1,
                                                    const Eigen::Vector3d& p2,
                                                    const Eigen::Vector3d& d2);

// Metres per map unit from the camera's height: the GPR origin touches the
// deck, so the calibration's camera-to-GPR offset along the deck normal is the
// camera's height in metres, and the frames' distance to the deck plane is
// the same height in map units (each frame's, above the deck plane under it;
// the median over the frames).
double MetresPerUnitFromHeight(const CameraTrack& track, const Rigid3d& cam_from_gpr,
                               const std::vector<DeckPlane>& frame_deck);

// Every crossing of a valid plate edge by the GPR origin's track, in time order.
std::vector<Crossing> FindCrossings(const PlateMap& plates, const CameraTrack& track,
                                    const Rigid3d& cam_from_gpr, double metres_per_unit);

}  // namespace trisense::core
