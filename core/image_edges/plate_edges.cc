#include "core/image_edges/plate_edges.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include "core/geometry/principal_axes.h"

namespace trisense::core {

namespace {

constexpr double kCornerRadius = 0.06;  // x camera height: corners closer than this are one corner
constexpr double kJunctionTolerance =
    0.05;  // fraction of an edge: colour changes closer than this are one

struct UnionFind {
  std::vector<int> parent;
  int Find(int a) { return parent[a] == a ? a : parent[a] = Find(parent[a]); }
  void Join(int a, int b) { parent[Find(a)] = Find(b); }
};

std::optional<Eigen::Vector3d> OnPlane(const Rigid3d& cam_from_world, const Eigen::Vector2d& n,
                                       const Eigen::Vector3d& normal, double offset) {
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  const Eigen::Vector3d c = world_from_cam.translation;
  const Eigen::Vector3d d = world_from_cam.rotation * Eigen::Vector3d(n.x(), n.y(), 1.0);
  const double denom = normal.dot(d);
  if (std::abs(denom) < 1e-9) return std::nullopt;
  const double t = (offset - normal.dot(c)) / denom;
  if (t <= 0) return std::nullopt;
  return c + t * d;
}

// A colour change on a side parallel to the camera's travel is found along
// the side to about a pixel, and along the baseline that error becomes
// depth: centimetres for a few frames. The plate's top is a plane the four
// corners fix well (each is found in both image directions), so such points
// are placed where their rays meet that plane, averaged over their frames.
void OntoPlateTop(PlateMap& map, PlateEdges& plate, const std::vector<Rigid3d>& poses) {
  std::vector<Eigen::Vector3d> corners;
  int viewer_frame = -1;
  for (int c : plate.corner_point) {
    if (c < 0 || !map.points[c].valid) continue;
    corners.push_back(map.points[c].xyz);
    viewer_frame = map.points[c].frames.front();
  }
  if (corners.size() < 3) return;
  const PrincipalAxes top = FitPrincipalAxes(corners);
  Eigen::Vector3d normal = top.PlaneNormal();
  if (normal.dot(poses[viewer_frame].Inverse().translation - top.mean) < 0) normal = -normal;
  plate.top_normal = normal;
  const double offset = normal.dot(top.mean);
  for (EdgePoint& p : map.points) {
    if (p.plate != plate.id || p.side < 0 || !p.valid) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (size_t i = 0; i < p.frames.size(); ++i) {
      if (const std::optional<Eigen::Vector3d> x =
              OnPlane(poses[p.frames[i]], p.normalized[i], normal, offset)) {
        sum += *x;
        ++n;
      }
    }
    if (n > 0) p.xyz = sum / n;
  }
}

}  // namespace

bool FitPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& viewer,
              Eigen::Vector3d* normal, double* offset) {
  if (points.size() < 3) return false;
  std::mt19937 gen(7);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  // Spread of the points sets the inlier band.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double spread = 0.0;
  for (const auto& p : points) spread += (p - mean).norm() / points.size();
  const double band = 0.01 * spread;
  size_t best_count = 0;
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_o = 0.0;
  for (int it = 0; it < 300; ++it) {
    const Eigen::Vector3d& a = points[pick(gen)];
    const Eigen::Vector3d& b = points[pick(gen)];
    const Eigen::Vector3d& c = points[pick(gen)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    n.normalize();
    const double o = n.dot(a);
    size_t count = 0;
    for (const auto& p : points) count += std::abs(n.dot(p) - o) < band;
    if (count > best_count) {
      best_count = count;
      best_n = n;
      best_o = o;
    }
  }
  // Least squares on the inliers.
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : points) {
    if (std::abs(best_n.dot(p) - best_o) < 3 * band) inliers.push_back(p);
  }
  if (inliers.size() < 3) return false;
  const PrincipalAxes fit = FitPrincipalAxes(inliers);
  Eigen::Vector3d n = fit.PlaneNormal();
  if (n.dot(viewer - fit.mean) < 0) n = -n;
  *normal = n;
  *offset = n.dot(fit.mean);
  return true;
}

namespace {

// The deck plane under each posed frame: the plane of the deck points
// within 45 degrees of its optical axis in both image directions (the
// shipped scenarios' cameras see 30 degrees either side, so the plane rests
// on the deck in view and a margin around it), where there are enough of
// them, the whole deck's plane otherwise.
constexpr size_t kMinLocalDeckPoints = 30;
constexpr size_t kMaxLocalDeckPoints = 400;

std::vector<DeckPlane> LocalDeckPlanes(const PlateMap& map, const std::vector<Rigid3d>& poses,
                                       const std::vector<char>& has_pose,
                                       const std::vector<Eigen::Vector3d>& deck_points) {
  std::vector<DeckPlane> planes(poses.size());
  std::vector<Eigen::Vector3d> near;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (!has_pose[k]) continue;
    const Eigen::Vector3d c = poses[k].Inverse().translation;
    DeckPlane& plane = planes[k];
    plane.normal = map.deck_normal;
    plane.offset = map.deck_offset;
    near.clear();
    for (const Eigen::Vector3d& p : deck_points) {
      const Eigen::Vector3d q = poses[k] * p;
      if (q.z() > 0 && std::abs(q.x()) < q.z() && std::abs(q.y()) < q.z()) near.push_back(p);
    }
    if (near.size() > kMaxLocalDeckPoints) {
      const size_t stride = near.size() / kMaxLocalDeckPoints + 1;
      for (size_t i = 0; i * stride < near.size(); ++i) near[i] = near[i * stride];
      near.resize((near.size() + stride - 1) / stride);
    }
    Eigen::Vector3d normal;
    double offset;
    if (near.size() >= kMinLocalDeckPoints && FitPlane(near, c, &normal, &offset)) {
      plane.normal = normal;
      plane.offset = offset;
      plane.local = true;
    }
    plane.camera_height = plane.normal.dot(c) - plane.offset;
  }
  return planes;
}

}  // namespace

namespace {

// Canonical corners: running means of the corners' footprints on the deck,
// grouped (union-find) by the sightings that saw them together.
struct Corner {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  std::vector<int> frames;
  std::vector<Eigen::Vector2d> normalized;
  Eigen::Vector3d Mean() const { return sum / count; }
};
struct CornerClusters {
  std::vector<Corner> corners;
  UnionFind groups;
  // Per frame, sighting and corner: its canonical corner (or -1).
  std::vector<std::vector<std::vector<int>>> assigned;
  // Per canonical corner: its plate and its index in the plate (or -1).
  std::vector<int> plate_of_corner, index_in_plate;
};

CornerClusters ClusterCorners(const std::vector<std::vector<PlateSighting>>& sightings,
                              const std::vector<Rigid3d>& poses, const std::vector<char>& has_pose,
                              const std::vector<DeckPlane>& planes) {
  CornerClusters out;
  std::vector<Corner>& corners = out.corners;
  out.assigned.resize(sightings.size());
  for (size_t k = 0; k < sightings.size(); ++k) {
    out.assigned[k].resize(sightings[k].size());
    if (!has_pose[k]) continue;
    for (size_t s = 0; s < sightings[k].size(); ++s) {
      const PlateSighting& sight = sightings[k][s];
      std::vector<int>& assigned = out.assigned[k][s];
      assigned.assign(sight.corners.size(), -1);
      int first = -1;
      for (size_t c = 0; c < sight.corners.size(); ++c) {
        if (!sight.corner_valid[c]) continue;
        const std::optional<Eigen::Vector3d> x =
            OnPlane(poses[k], sight.corners[c], planes[k].normal, planes[k].offset);
        if (!x) continue;
        int best = -1;
        double best_d = kCornerRadius * planes[k].camera_height;
        for (size_t i = 0; i < corners.size(); ++i) {
          const double d = (corners[i].Mean() - *x).norm();
          if (d < best_d) {
            best_d = d;
            best = static_cast<int>(i);
          }
        }
        if (best < 0) {
          corners.emplace_back();
          out.groups.parent.push_back(static_cast<int>(out.groups.parent.size()));
          best = static_cast<int>(corners.size()) - 1;
        }
        corners[best].sum += *x;
        ++corners[best].count;
        corners[best].frames.push_back(static_cast<int>(k));
        corners[best].normalized.push_back(sight.corners[c]);
        assigned[c] = best;
        if (first >= 0) out.groups.Join(first, best);
        first = best;
      }
    }
  }
  out.plate_of_corner.assign(corners.size(), -1);
  out.index_in_plate.assign(corners.size(), -1);
  return out;
}

// Plates: groups of corners seen together; each keeps the four seen most
// often, counter-clockwise seen from above (from the cameras' side).
void AddPlates(CornerClusters& c, PlateMap& map) {
  const std::vector<Corner>& corners = c.corners;
  std::map<int, std::vector<int>> by_group;
  for (size_t i = 0; i < corners.size(); ++i) {
    if (corners[i].count >= 2)
      by_group[c.groups.Find(static_cast<int>(i))].push_back(static_cast<int>(i));
  }
  for (auto& [root, members] : by_group) {
    if (members.size() < 4) continue;
    std::sort(members.begin(), members.end(),
              [&](int a, int b) { return corners[a].count > corners[b].count; });
    members.resize(4);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int m : members) centre += corners[m].Mean() / 4.0;
    const Eigen::Vector3d up = map.frame_deck[corners[members[0]].frames.front()].normal;
    const Eigen::Vector3d u = (corners[members[0]].Mean() - centre).normalized();
    const Eigen::Vector3d v = up.cross(u);
    std::sort(members.begin(), members.end(), [&](int a, int b) {
      const Eigen::Vector3d da = corners[a].Mean() - centre, db = corners[b].Mean() - centre;
      return std::atan2(da.dot(v), da.dot(u)) < std::atan2(db.dot(v), db.dot(u));
    });
    PlateEdges plate;
    plate.id = static_cast<int>(map.plates.size());
    plate.top_normal = up;
    for (int k = 0; k < 4; ++k) {
      EdgePoint p;
      p.plate = plate.id;
      p.corner = k;
      p.frames = corners[members[k]].frames;
      p.normalized = corners[members[k]].normalized;
      plate.corner_point[k] = static_cast<int>(map.points.size());
      map.points.push_back(std::move(p));
      c.plate_of_corner[members[k]] = plate.id;
      c.index_in_plate[members[k]] = k;
    }
    map.plates.push_back(plate);
  }
}

// The colour changes on each plate edge, matched across sightings by their
// fraction along it: one edge point each.
void AddJunctions(const std::vector<std::vector<PlateSighting>>& sightings,
                  const std::vector<char>& has_pose, const CornerClusters& c, PlateMap& map) {
  struct Junction {
    double fraction_sum = 0.0;
    int count = 0;
    int point = -1;
  };
  std::map<std::pair<int, int>, std::vector<Junction>> junctions;  // (plate, side) -> clusters
  for (size_t k = 0; k < sightings.size(); ++k) {
    if (!has_pose[k]) continue;
    for (size_t s = 0; s < sightings[k].size(); ++s) {
      const PlateSighting& sight = sightings[k][s];
      const std::vector<int>& assigned = c.assigned[k][s];
      const size_t m = sight.corners.size();
      for (size_t i = 0; i < m; ++i) {
        const int a = assigned[i], b = assigned[(i + 1) % m];
        if (a < 0 || b < 0 || c.plate_of_corner[a] < 0 ||
            c.plate_of_corner[a] != c.plate_of_corner[b])
          continue;
        const int plate = c.plate_of_corner[a];
        const int ia = c.index_in_plate[a], ib = c.index_in_plate[b];
        int side;
        bool reversed;
        if ((ia + 1) % 4 == ib) {
          side = ia;
          reversed = false;
        } else if ((ib + 1) % 4 == ia) {
          side = ib;
          reversed = true;
        } else {
          continue;  // a diagonal: not an edge
        }
        for (size_t q = 0; q < sight.junction_fraction[i].size(); ++q) {
          const double f =
              reversed ? 1.0 - sight.junction_fraction[i][q] : sight.junction_fraction[i][q];
          std::vector<Junction>& list = junctions[{plate, side}];
          Junction* hit = nullptr;
          for (Junction& j : list) {
            if (std::abs(j.fraction_sum / j.count - f) < kJunctionTolerance) hit = &j;
          }
          if (!hit) {
            list.emplace_back();
            hit = &list.back();
            EdgePoint p;
            p.plate = plate;
            p.side = side;
            hit->point = static_cast<int>(map.points.size());
            map.points.push_back(p);
          }
          hit->fraction_sum += f;
          ++hit->count;
          map.points[hit->point].frames.push_back(static_cast<int>(k));
          map.points[hit->point].normalized.push_back(sight.junctions[i][q]);
        }
      }
    }
  }
}

}  // namespace

PlateMap AssociatePlates(const std::vector<std::vector<PlateSighting>>& sightings,
                         const std::vector<Rigid3d>& poses, const std::vector<char>& has_pose,
                         const std::vector<Eigen::Vector3d>& deck_points) {
  PlateMap map;
  Eigen::Vector3d viewer = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < poses.size(); ++k) {
    if (has_pose[k]) {
      viewer = poses[k].Inverse().translation;
      break;
    }
  }
  if (!FitPlane(deck_points, viewer, &map.deck_normal, &map.deck_offset)) return map;
  map.frame_deck = LocalDeckPlanes(map, poses, has_pose, deck_points);
  CornerClusters clusters = ClusterCorners(sightings, poses, has_pose, map.frame_deck);
  AddPlates(clusters, map);
  AddJunctions(sightings, has_pose, clusters, map);
  return map;
}

void TriangulatePlates(PlateMap& map, const std::vector<Rigid3d>& poses) {
  for (EdgePoint& p : map.points) {
    p.valid = false;
    if (p.frames.size() < 3) continue;
    std::vector<ViewRay> views;
    for (size_t i = 0; i < p.frames.size(); ++i)
      views.push_back({poses[p.frames[i]], p.normalized[i]});
    const std::optional<Eigen::Vector3d> x = TriangulateDlt(views);
    if (!x) continue;
    bool in_front = true;
    for (const ViewRay& v : views) in_front = in_front && DepthIn(v.cam_from_world, *x) > 0;
    if (!in_front) continue;
    p.xyz = *x;
    p.valid = true;
  }
  for (PlateEdges& plate : map.plates) {
    OntoPlateTop(map, plate, poses);
    for (int side = 0; side < 4; ++side) {
      EdgeLine& line = plate.edges[side];
      line = EdgeLine();
      const EdgePoint& a = map.points[plate.corner_point[side]];
      const EdgePoint& b = map.points[plate.corner_point[(side + 1) % 4]];
      std::vector<Eigen::Vector3d> pts;
      if (a.valid) pts.push_back(a.xyz);
      if (b.valid) pts.push_back(b.xyz);
      for (const EdgePoint& p : map.points) {
        if (p.plate == plate.id && p.side == side && p.valid) pts.push_back(p.xyz);
      }
      if (!a.valid || !b.valid || pts.size() < 2) continue;
      const PrincipalAxes fit = FitPrincipalAxes(pts);
      const Eigen::Vector3d& mean = fit.mean;
      Eigen::Vector3d d = fit.LineDirection();
      if (d.dot(b.xyz - a.xyz) < 0) d = -d;
      line.point = mean;
      line.direction = d;
      line.t_begin = d.dot(a.xyz - mean);
      line.t_end = d.dot(b.xyz - mean);
      line.points = static_cast<int>(pts.size());
      line.valid = true;
    }
  }
}

}  // namespace trisense::core
