#pragma once
// A rolling shutter exposes image row v at (v + 0.5) / H - 0.5 of the readout
// after the frame's moment (its middle row's), so while the camera moves
// each row sees the deck from a slightly different pose: at 0.4 m/s from
// 1.2 m a 20 ms readout shifts the first and last rows 4-5 px apart. To
// first order a point moves in the image by its image velocity times that
// time; each keypoint is moved back to where it would be at the frame's
// moment, from the camera's motion (its twist) and the scene's depth.
//
// With the point's camera coordinates X moving as dX/dt = W X + b (W the
// skew matrix of the angular rate, b the translational rate, both in the
// frame's own camera frame, map units), its normalised image point
// x = (X/Z, Y/Z) moves as
//   dx/dt = (W p)_xy - x (W p)_z + (b_xy - x b_z) / Z,   p = (x, y, 1),
// and the keypoint seen at x_obs is taken at x_obs - dt(v) dx/dt.

#include <Eigen/Core>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/vo/features.h"

namespace trisense::core {

// How the camera moves at a frame: the rates of change of a point's camera
// coordinates (per second), and the scene's depth (map units).
struct FrameMotion {
  Eigen::Vector3d angular_rad_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_per_s = Eigen::Vector3d::Zero();
  double depth = 1.0;
  bool known = false;  // false: no motion known, nothing to correct
};

// The motion between two poses dt_s apart, at the later one's frame:
// X_1 = R X_0 + t, so W = log(R) / dt, b = t / dt.
FrameMotion MotionBetween(const Rigid3d& cam_from_world0, const Rigid3d& cam_from_world1,
                          double dt_s, double depth);

// Each keypoint's normalised coordinates from its pixel through `camera`,
// moved to the frame's moment for a readout of camera.rolling_shutter_s.
void Undistort(Features& features, const CameraModel& camera, const FrameMotion& motion);

}  // namespace trisense::core
