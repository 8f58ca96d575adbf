#include "core/vo/map.h"

#include <algorithm>

#include "core/io/check.h"

namespace trisense::core {

Keyframe& Map::AddKeyframe(int frame, const Rigid3d& cam_from_world, Features features,
                           int segment) {
  Keyframe kf;
  kf.id = static_cast<int>(keyframes_.size());
  kf.frame = frame;
  kf.segment = segment;
  kf.cam_from_world = cam_from_world;
  kf.point_of.assign(features.size(), -1);
  kf.features = std::move(features);
  keyframes_.push_back(std::move(kf));
  return keyframes_.back();
}

int Map::AddPoint(const Eigen::Vector3d& xyz, const std::vector<Observation>& observations) {
  MapPoint p;
  p.id = static_cast<int>(points_.size());
  p.xyz = xyz;
  TS_CHECK(!observations.empty());
  p.first_keyframe = observations.front().keyframe;
  p.descriptor_kf = observations.back().keyframe;
  p.descriptor_kp = observations.back().keypoint;
  points_.push_back(p);
  for (const Observation& o : observations) AddObservation(p.id, o.keyframe, o.keypoint);
  return p.id;
}

void Map::AddObservation(int id, int kf, int kp) {
  Keyframe& k = keyframes_[kf];
  if (k.point_of[kp] >= 0) return;
  MapPoint& p = points_[id];
  for (const Observation& o : p.observations) {
    if (o.keyframe == kf) return;  // one observation per keyframe
  }
  k.point_of[kp] = id;
  p.observations.push_back({kf, kp});
}

void Map::RemoveObservation(int id, int kf, int kp) {
  MapPoint& p = points_[id];
  auto it = std::find_if(p.observations.begin(), p.observations.end(), [&](const Observation& o) {
    return o.keyframe == kf && o.keypoint == kp;
  });
  if (it == p.observations.end()) return;
  p.observations.erase(it);
  keyframes_[kf].point_of[kp] = -1;
  if (p.descriptor_kf == kf && !p.observations.empty()) {
    p.descriptor_kf = p.observations.back().keyframe;
    p.descriptor_kp = p.observations.back().keypoint;
  }
  if (p.observations.size() < 2) MarkBad(id);
}

void Map::MarkBad(int id) {
  MapPoint& p = points_[id];
  for (const Observation& o : p.observations) keyframes_[o.keyframe].point_of[o.keypoint] = -1;
  p.observations.clear();
  p.bad = true;
}

void Map::Merge(int from, int into) {
  if (from == into || points_[from].bad || points_[into].bad) return;
  const std::vector<Observation> moved = points_[from].observations;
  MarkBad(from);
  for (const Observation& o : moved) AddObservation(into, o.keyframe, o.keypoint);
  points_[into].visible += points_[from].visible;
  points_[into].found += points_[from].found;
}

const std::uint8_t* Map::Descriptor(int id) const {
  const MapPoint& p = points_[id];
  return keyframes_[p.descriptor_kf].features.Descriptor(p.descriptor_kp);
}

int Map::GoodPoints() const {
  return static_cast<int>(
      std::count_if(points_.begin(), points_.end(), [](const MapPoint& p) { return !p.bad; }));
}

}  // namespace trisense::core
