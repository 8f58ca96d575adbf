#pragma once
// The types the fusion's stages hand each other: the camera track, a plate
// edge's crossing by the GPR origin (a virtual pose), a TSSM, the frames'
// sync to the encoder and the GPR; and the track's geometry that every stage
// after the VO measures with (the GPR origin of a pose, the length along the
// origin's track, paper eqs. 2, 4 and 8). A stage depends on this library,
// not on the stage that made what it reads.

#include <vector>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"

namespace trisense::core {

// The frames that have a pose, in time order.
struct CameraTrack {
  std::vector<int> frame;  // index in the dataset's frames
  std::vector<double> t_s;
  std::vector<Rigid3d> cam_from_world;
  // The VO map each pose is in (empty: one map). Two maps the VO never
  // merged share no points: across their border the track runs on as the
  // VO's motion placed the new map.
  std::vector<int> map;
};

// The GPR origin's crossing of a plate edge between two frames (eq. 1).
struct Crossing {
  int plate = 0;
  int side = 0;
  int k = 0;                                      // track index of the frame before the crossing
  double fraction = 0.0;                          // towards track index k + 1 (0..1)
  bool entering = false;                          // into the plate
  double t_s = 0.0;                               // camera clock
  Eigen::Vector3d gpr = Eigen::Vector3d::Zero();  // virtual GPR origin
  Rigid3d cam_from_world;                         // virtual camera pose
};

// A three-sensor synchronisation moment: a camera crossing matched to a bar end.
struct Tssm {
  int p = 0;          // 1-based, in travel order
  Crossing crossing;  // camera side (virtual pose)
  double scan = 0.0;  // GPR side: fractional scan j_p
  double l_m = 0.0;   // encoder reading l_(j_p)
};

// Each frame's encoder reading and GPR scan (paper eqs. 3-5).
struct FrameSync {
  std::vector<double> l_m;   // encoder reading per track index
  std::vector<double> scan;  // fractional GPR scan per track index
};

// World position of the GPR origin for a camera pose; the calibration's
// translation is in metres, the map in units of `metres_per_unit`.
Eigen::Vector3d GprOrigin(const Rigid3d& cam_from_world, const Rigid3d& cam_from_gpr,
                          double metres_per_unit);
std::vector<Eigen::Vector3d> GprTrack(const CameraTrack& track, const Rigid3d& cam_from_gpr,
                                      double metres_per_unit);

// Length of the track from fraction fraction_a after point k_a to fraction
// fraction_b after point k_b (paper eqs. 2, 4, 8: the first partial segment,
// the whole segments between, the last partial segment). Negative if b is
// before a.
double TrackLength(const std::vector<Eigen::Vector3d>& track, int k_a, double fraction_a, int k_b,
                   double fraction_b);

}  // namespace trisense::core
