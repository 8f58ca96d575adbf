#include "core/vo/pose_triangulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <opencv2/imgcodecs.hpp>

#include "core/geometry/triangulation.h"
#include "core/vo/features.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

namespace {

// For each feature of `a`, its best match in `b` if it passes the ratio test
// and is mutual; -1 otherwise.
std::vector<int> MutualMatches(const Features& a, const Features& b, double ratio) {
  const auto best_of = [](const Features& from, const Features& to, size_t i, int* second) {
    int best = -1, d1 = std::numeric_limits<int>::max(), d2 = d1;
    for (size_t j = 0; j < to.size(); ++j) {
      const int d = DescriptorDistance(from.Descriptor(i), to.Descriptor(j));
      if (d < d1) {
        d2 = d1;
        d1 = d;
        best = static_cast<int>(j);
      } else if (d < d2) {
        d2 = d;
      }
    }
    *second = d2;
    return std::make_pair(best, d1);
  };
  std::vector<int> match(a.size(), -1);
  for (size_t i = 0; i < a.size(); ++i) {
    int second = 0;
    const auto [j, d] = best_of(a, b, i, &second);
    if (j < 0 || d > ratio * second) continue;
    int back_second = 0;
    if (best_of(b, a, static_cast<size_t>(j), &back_second).first == static_cast<int>(i))
      match[i] = j;
  }
  return match;
}

}  // namespace

Expected<std::vector<Eigen::Vector3d>> TriangulateWithPoses(const std::filesystem::path& camera_dir,
                                                            const std::vector<FrameRecord>& frames,
                                                            const VoResult& vo,
                                                            const ExtractorOptions& extractor,
                                                            const PoseTriangulationOptions& o) {
  std::vector<int> posed;
  for (size_t f = 0; f < vo.frames.size() && f < frames.size(); ++f) {
    if (vo.frames[f].has_pose()) posed.push_back(static_cast<int>(f));
  }
  std::vector<Eigen::Vector3d> points;
  if (static_cast<int>(posed.size()) <= o.frame_gap) return points;
  const int span = static_cast<int>(posed.size()) - o.frame_gap;
  const CameraModel& camera = vo.camera;
  const double min_parallax = o.min_parallax_deg * std::numbers::pi / 180.0;
  const double max_error_px = o.max_error_px * std::max(1.0, camera.PixelScale());
  for (int p = 0; p < o.pairs; ++p) {
    const int i = posed[static_cast<size_t>((p + 0.5) * span / o.pairs)];
    const int k = posed[static_cast<size_t>((p + 0.5) * span / o.pairs) + o.frame_gap];
    Features f[2];
    for (int side = 0; side < 2; ++side) {
      const std::filesystem::path image = camera_dir / frames[side ? k : i].file;
      const cv::Mat gray = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
      if (gray.empty()) return Status::Error(image.string() + ": cannot read image");
      f[side] = ExtractFeatures(gray, camera, extractor);
    }
    const Rigid3d& pose_i = vo.frames[i].cam_from_world;
    const Rigid3d& pose_k = vo.frames[k].cam_from_world;
    const std::vector<int> match = MutualMatches(f[0], f[1], o.ratio);
    for (size_t a = 0; a < match.size(); ++a) {
      if (match[a] < 0) continue;
      const std::vector<ViewRay> views = {{pose_i, f[0].normalized[a]},
                                          {pose_k, f[1].normalized[match[a]]}};
      const std::optional<Eigen::Vector3d> x = TriangulateDlt(views);
      if (!x || MaxParallaxRad(views, *x) < min_parallax) continue;
      bool good = true;
      for (const ViewRay& v : views) {
        const Eigen::Vector3d c = v.cam_from_world * *x;
        const double error_px =
            c.z() > 0
                ? (Eigen::Vector2d(c.x() / c.z(), c.y() / c.z()) - v.normalized).norm() * camera.fx
                : std::numeric_limits<double>::infinity();
        good = good && error_px <= max_error_px;
      }
      if (good) points.push_back(*x);
    }
  }
  return points;
}

}  // namespace trisense::core
