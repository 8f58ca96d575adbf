#pragma once
// The files of DIR/fused (DESIGN.md section 3), written from the fusion's
// results: the metric camera trajectory, every GPR scan's pose, the matched
// TSSMs with their virtual poses, and the map as PLY.

#include <filesystem>
#include <vector>

#include "core/correspondence/correspondence.h"
#include "core/georef/georef.h"
#include "core/image_edges/plate_edges.h"
#include "core/io/status.h"
#include "core/virtual_poses/virtual_poses.h"

namespace trisense::core {

Status WriteCameraTrajectory(const std::filesystem::path& path, const CameraTrack& track);
// j,l_m,x_m,y_m,z_m,qx,qy,qz,qw: the GPR frame's pose in W for every scan.
Status WriteGprScans(const std::filesystem::path& path, const std::vector<GeorefScan>& scans);
// p,scan,l_m,frame,alpha,plate,edge,entering,t_s, the virtual camera pose and GPR origin.
Status WriteTssms(const std::filesystem::path& path, const std::vector<Tssm>& tssms,
                  const CameraTrack& track);
// Map points (grey) and plate pattern points (red), metric, frame W.
Status WriteLandmarksPly(const std::filesystem::path& path,
                         const std::vector<Eigen::Vector3d>& points, const PlateMap& plates);

}  // namespace trisense::core
