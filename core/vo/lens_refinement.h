#pragma once
// The lens's radial distortion from the deck's shape. A camera looking down
// at a plane through a k1 that is off by dk sees the plane as a dome: a
// point at normalised radius r appears at r - dk r^3, which is where a
// surface whose depth grows as Z0 (1 - dk r^2) would put it, for every
// camera along the track; the map takes that dome and the camera track bends
// with it (the "doming" of near-parallel photogrammetry, James and Robson
// 2014). Bundle adjustment alone cannot tell the two apart. A deck has no
// such curvature: its grade is a plane, a vertical curve's radius is
// hundreds of metres or more, and its crown is two planes (a view with the
// crown line in it is left out: its ridge reads as a dome several times a
// calibration's error). So the dome's curvature, measured in each
// keyframe's view and taken over the survey, is the lens's k1 error:
// k1 <- k1 - A, where A is clear of its own noise. What stands off the deck (a plate's
// raised top: a dome or a bowl wherever it is in the view) is left out. (The
// quartic term, k2's, is fitted so that it does not bias A; it is too
// correlated with A over a view to correct k2 by: on a paper_bridge survey
// it took k2 from 0.0103 to 0.0035 against a true 0.01.)

#include "core/geometry/camera_model.h"
#include "core/vo/features.h"
#include "core/vo/map.h"

namespace trisense::core {

struct DomeCurvature {
  double a = 0.0;     // median over the keyframes of (Axx + Ayy) / 2
  double b = 0.0;     // and of B (not used: see above)
  double a_se = 0.0;  // the standard error of a (from the keyframes' robust spread)
  int keyframes = 0;  // keyframes with enough points to fit
};

// Each keyframe's depth over its view, fitted robustly to
//   Z / Z0 = 1 + c1 x + c2 y + Axx x^2 + Axy x y + Ayy y^2 + B r^4
// (x, y its points' normalised coordinates, r^2 = x^2 + y^2), and the
// medians over the keyframes with at least `min_points` points and no ridge
// in view of (Axx + Ayy) / 2 and of B.
DomeCurvature MeasureDome(const Map& map, int min_points = 60);

// A feature set's undistorted normalised coordinates again, through `camera`.
void Renormalize(Features& features, const CameraModel& camera);

}  // namespace trisense::core
