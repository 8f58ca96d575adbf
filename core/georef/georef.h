#pragma once
// Georeferencing (paper IV): every GPR scan gets a metric 3D pose. The sync
// gives each frame a fractional scan; scan j's pose is the camera pose
// interpolated between the two frames whose scans bracket j, carried to the
// antenna by T_cam_from_gpr. Scans before the first frame or after the last
// take that frame's pose and are flagged.

#include <vector>

#include "core/geometry/rigid3.h"
#include "core/sync/sync.h"
#include "core/virtual_poses/virtual_poses.h"

namespace trisense::core {

struct GeorefScan {
  int j = 0;
  double l_m = 0.0;
  Rigid3d world_from_gpr;
  bool clamped = false;  // outside the frames' span
};

std::vector<GeorefScan> Georeference(int scans, double scans_per_m, const CameraTrack& track,
                                     const FrameSync& sync, const Rigid3d& cam_from_gpr);

}  // namespace trisense::core
