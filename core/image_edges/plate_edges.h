#pragma once
// The plates' edges in 3D from many images (paper IV-B.2): plate sightings
// are told apart and their corners and colour changes matched across images
// by where they fall on the deck (the plane of the map points, through each
// image's pose), then every such point is triangulated from all its images
// with the camera poses, and each edge's line is fitted to its points by SVD:
// L = p + t d, p the mean, d the first singular vector.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"
#include "core/geometry/triangulation.h"
#include "core/image_edges/plate_detector.h"

namespace trisense::core {

// A plate point seen in several frames: a corner or a colour change on an edge.
struct EdgePoint {
  int plate = 0;
  int side = -1;            // -1 for a corner
  int corner = -1;          // for a corner, its index around the plate
  std::vector<int> frames;  // frames it was seen in
  std::vector<Eigen::Vector2d> normalized;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // triangulated, map frame
  bool valid = false;
};

struct EdgeLine {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // p1: the mean of its points
  Eigen::Vector3d direction =
      Eigen::Vector3d::UnitX();       // d1: unit, from corner `side` to corner `side + 1`
  double t_begin = 0.0, t_end = 0.0;  // extent of the edge along d1 (the corners)
  int points = 0;
  bool valid = false;
};

struct PlateEdges {
  int id = 0;
  Eigen::Vector3d top_normal = Eigen::Vector3d::UnitZ();  // unit, towards the cameras
  std::array<int, 4> corner_point{
      {-1, -1, -1, -1}};  // EdgePoint index of each corner, counter-clockwise seen from above
  std::array<EdgeLine, 4> edges;  // edge i from corner i to corner i + 1
};

// The deck plane under one frame, in the map: a monocular map bends and
// changes scale along a long deck, so the plane of the whole deck can be far
// from the deck a frame sees.
struct DeckPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, towards the camera
  double offset = 0.0;                                // plane: normal . x = offset
  double camera_height = 0.0;                         // the frame's camera above it
  bool local = false;  // fitted to the deck points in the frame's view (else the whole deck's)
};

struct PlateMap {
  std::vector<EdgePoint> points;
  std::vector<PlateEdges> plates;
  Eigen::Vector3d deck_normal = Eigen::Vector3d::UnitZ();  // the whole deck's plane: unit, towards
  double deck_offset = 0.0;                                // the cameras; normal . x = offset
  std::vector<DeckPlane> frame_deck;  // under each posed frame (by frame index, as the sightings),
                                      // in the map as it was associated (before any scaling)
};

// Groups the sightings of all frames (sightings[k], camera poses poses[k];
// frames without a pose have empty sightings) into plates and points, by
// where their corners fall on the deck plane under each frame.
// `deck_points` are points on the deck (map points, or points triangulated
// with the poses), to which the deck planes are fitted.
PlateMap AssociatePlates(const std::vector<std::vector<PlateSighting>>& sightings,
                         const std::vector<Rigid3d>& poses, const std::vector<char>& has_pose,
                         const std::vector<Eigen::Vector3d>& deck_points);

// Triangulates every point with the given poses (the colour changes on the
// plate's top plane through its corners), fits the edge lines and the top's
// normal.
void TriangulatePlates(PlateMap& map, const std::vector<Rigid3d>& poses);

// Plane through points by RANSAC and least squares: normal . x = offset, normal towards `viewer`.
bool FitPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& viewer,
              Eigen::Vector3d* normal, double* offset);

}  // namespace trisense::core
