#pragma once
// Synthetic features for VO tests: 3D points seen by two cameras, with the
// same random descriptor in both views so matching is exact, and pixel noise.

#include <random>
#include <vector>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/vo/features.h"

namespace trisense::core::testing {

inline Features Project(const std::vector<Eigen::Vector3d>& points, const Rigid3d& cam_from_world,
                        const CameraModel& camera, double noise_px, std::uint32_t seed,
                        std::vector<int>* kept = nullptr) {
  Features f;
  f.scale_factor = 1.2;
  for (int l = 0; l < 8; ++l) f.level_sigma_.push_back(std::pow(1.2, l));
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<std::array<std::uint8_t, 32>> descs;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d c = cam_from_world * points[i];
    const std::optional<Eigen::Vector2d> px = camera.Project(c);
    if (!px || !camera.InImage(*px, 1.0)) continue;
    const Eigen::Vector2d p = *px + Eigen::Vector2d(noise(gen), noise(gen));
    cv::KeyPoint kp(static_cast<float>(p.x()), static_cast<float>(p.y()), 31.0f);
    kp.octave = 0;
    f.keypoints.push_back(kp);
    f.normalized.push_back(camera.PixelToNormalized(p));
    std::mt19937 dgen(static_cast<std::uint32_t>(i * 7919 + 17));  // the point's own descriptor
    std::array<std::uint8_t, 32> d;
    for (auto& b : d) b = static_cast<std::uint8_t>(dgen());
    descs.push_back(d);
    if (kept) kept->push_back(static_cast<int>(i));
  }
  f.descriptors = cv::Mat(static_cast<int>(descs.size()), 32, CV_8U);
  for (size_t i = 0; i < descs.size(); ++i)
    std::copy(descs[i].begin(), descs[i].end(),
              f.descriptors.ptr<std::uint8_t>(static_cast<int>(i)));
  f.BuildGrid(camera.width, camera.height);
  return f;
}

// Points on the plane z = depth in front of the first camera, or scattered in depth.
inline std::vector<Eigen::Vector3d> Scene(bool planar, int n, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> xy(-0.7, 0.7), z(0.6, 2.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.push_back({xy(gen), xy(gen) * 0.75, planar ? 1.2 : z(gen)});
  return pts;
}

}  // namespace trisense::core::testing
