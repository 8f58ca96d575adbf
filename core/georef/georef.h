#pragma once
// Georeferencing (paper IV): every GPR scan gets a metric 3D pose. The sync
// gives each frame a fractional scan; scan j's pose is the camera pose
// interpolated between the two frames whose scans bracket j, carried to the
// antenna by T_cam_from_gpr. Scans before the first frame or after the last
// take that frame's pose and are flagged.

#include <vector>

#include "core/fusion_types/fusion_types.h"
#include "core/geometry/rigid3.h"
#include "core/sync/sync.h"

namespace trisense::core {

struct GeorefScan {
  int j = 0;
  double l_m = 0.0;
  Rigid3d world_from_gpr;
  // False for a scan without a pose of its own: outside the posed frames'
  // span (it takes the nearest frame's pose), or between two posed frames
  // with frames between them that have none (VO lost, or an import's gap).
  bool posed = true;
};

std::vector<GeorefScan> Georeference(int scans, double scans_per_m, const CameraTrack& track,
                                     const FrameSync& sync, const Rigid3d& cam_from_gpr);

}  // namespace trisense::core
