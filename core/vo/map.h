#pragma once
// The visual map: keyframes (poses and their features) and map points (3D
// positions with the keyframe keypoints that observe them). Ids are indices;
// culled points are flagged, never erased, so ids stay valid.

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"
#include "core/vo/features.h"

namespace trisense::core {

struct Keyframe {
  int id = 0;
  int frame = 0;    // index of the camera frame it was made from
  int segment = 0;  // the map it was made in (VisualOdometry: maps started when the track was lost)
  Rigid3d cam_from_world;
  Features features;
  std::vector<int> point_of;  // map point id per keypoint, -1 for none

  Eigen::Vector3d Centre() const { return cam_from_world.Inverse().translation; }
};

struct Observation {
  int keyframe = 0;
  int keypoint = 0;
};

struct MapPoint {
  int id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::vector<Observation> observations;
  int descriptor_kf = 0;  // the observation whose descriptor stands for the point
  int descriptor_kp = 0;
  int first_keyframe = 0;
  int visible = 0;  // frames where it projected into the image
  int found = 0;    // frames where it was matched
  bool bad = false;
};

class Map {
 public:
  std::vector<Keyframe>& keyframes() { return keyframes_; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  std::vector<MapPoint>& points() { return points_; }
  const std::vector<MapPoint>& points() const { return points_; }

  Keyframe& AddKeyframe(int frame, const Rigid3d& cam_from_world, Features features,
                        int segment = 0);
  // A new point seen by the given keyframe keypoints.
  int AddPoint(const Eigen::Vector3d& xyz, const std::vector<Observation>& observations);
  // Records that keypoint `kp` of keyframe `kf` sees point `id` (if the keypoint is free).
  void AddObservation(int id, int kf, int kp);
  // Removes one keyframe keypoint's observation; the point goes bad below two observations.
  void RemoveObservation(int id, int kf, int kp);
  void MarkBad(int id);
  // Moves every observation of `from` to `into`, then marks `from` bad.
  void Merge(int from, int into);
  const std::uint8_t* Descriptor(int id) const;
  int GoodPoints() const;

 private:
  std::vector<Keyframe> keyframes_;
  std::vector<MapPoint> points_;
};

}  // namespace trisense::core
