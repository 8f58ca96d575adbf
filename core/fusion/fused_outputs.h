#pragma once
// The files of DIR/fused (DESIGN.md section 3), written from the fusion's
// results: the metric camera trajectory, every GPR scan's pose, the matched
// TSSMs with their virtual poses, the map, the tracks and the radargram as
// PLY (for MeshLab and CloudCompare), and what the viewer draws over each
// camera frame.

#include <array>
#include <filesystem>
#include <vector>

#include "core/correspondence/correspondence.h"
#include "core/geometry/camera_model.h"
#include "core/georef/georef.h"
#include "core/gpr/processing.h"
#include "core/gpr_events/gpr_events.h"
#include "core/image_edges/plate_edges.h"
#include "core/io/status.h"
#include "core/virtual_poses/virtual_poses.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

Status WriteCameraTrajectory(const std::filesystem::path& path, const CameraTrack& track);
// j,l_m,x_m,y_m,z_m,qx,qy,qz,qw,posed,sigma_m: the GPR frame's pose in W for
// every scan; posed 0 for a scan without a pose of its own (GeorefScan::posed);
// its 1 sigma relative to the first TSSM's GPR origin (docs/outputs.md, "Uncertainty").
Status WriteGprScans(const std::filesystem::path& path, const std::vector<GeorefScan>& scans,
                     const std::vector<double>& sigma_m);
// p,scan,l_m,frame,alpha,plate,edge,entering,t_s, the virtual camera pose and GPR origin,
// and sigma_m, the 1 sigma of that origin relative to the first TSSM's.
Status WriteTssms(const std::filesystem::path& path, const std::vector<Tssm>& tssms,
                  const CameraTrack& track, const std::vector<double>& sigma_m);
// The trusted map points (grey; `trusted` by point id, map_export.h) and the
// plate pattern points (red), metric, frame W.
Status WriteLandmarksPly(const std::filesystem::path& path,
                         const std::vector<Eigen::Vector3d>& points,
                         const std::vector<char>& trusted, const PlateMap& plates);
// The camera centres and the GPR origins as two polylines (binary little-endian
// PLY: vertices with colours, edges between consecutive vertices of a track).
Status WriteTrajectoryPly(const std::filesystem::path& path, const CameraTrack& track,
                          const std::vector<GeorefScan>& scans);
// The processed radargram `b` as a vertex-coloured mesh hanging under the GPR
// track: column j at scan j's origin, sample k at its depth v t / 2 along
// -`up` (v = c / sqrt(eps_r)); from time zero down, decimated to at most
// `max_columns` x `max_rows` (binary little-endian PLY).
Status WriteGprCurtainPly(const std::filesystem::path& path, const std::vector<GeorefScan>& scans,
                          const Bscan& b, double eps_r, const Eigen::Vector3d& up,
                          int max_columns = 1000, int max_rows = 100);
// frame,kind,group,u_px,v_px: per camera frame, the VO's inlier features
// (kind feature), the detected plate outlines (kind outline, one group per
// sighting, corners in order) and the plate points tracked over frames
// (kind edge_point, the group is the point's index), in distorted pixels (0.01 px).
Status WriteFrameOverlays(const std::filesystem::path& path, const CameraModel& camera,
                          const VoResult& vo,
                          const std::vector<std::vector<PlateSighting>>& sightings,
                          const PlateMap& plates);
// plate,visit,frames,first_frame,last_frame, then the top's corners
// c0_x_m ... c3_z_m in order around it (metric, frame W): each plate from all
// the frames that saw it (visit -1), and from each visit alone (the frames
// that saw it without a gap of kPlateVisitGapS: a pass over it), so that two
// passes' views of one plate can be compared.
Status WritePlates(const std::filesystem::path& path, const PlateMap& plates,
                   const std::vector<Rigid3d>& poses, const std::vector<char>& has_pose,
                   const std::vector<double>& frame_t_s);
inline constexpr double kPlateVisitGapS = 2.0;
// A plate's top as plates.csv holds it: its corners (frame W) from all its
// views (visit -1) or from one visit.
struct FusedPlate {
  int plate = 0, visit = -1, frames = 0, first_frame = 0, last_frame = 0;
  std::array<Eigen::Vector3d, 4> corners;
};

// The readers of what the writers above wrote (errors name the file, line
// and column): every scan's pose and its 1 sigma, and the plates.
struct FusedScan {
  GeorefScan scan;
  double sigma_m = 0.0;
};
Expected<std::vector<FusedScan>> ReadGprScans(const std::filesystem::path& path);
Expected<std::vector<FusedPlate>> ReadPlates(const std::filesystem::path& path);

// bar,start_scan,end_scan,start_m,end_m: the plate bars found in the radargram.
Status WriteGprBars(const std::filesystem::path& path, const std::vector<PlateBar>& bars);

}  // namespace trisense::core
