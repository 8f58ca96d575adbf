#include "core/plans/orthomosaic.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/stats/order_statistics.h"

namespace trisense::core {

namespace {

// Plan tiles of this many pixels a side; the tiles run in columns across the
// deck, so a frame is needed by a contiguous run of columns.
constexpr int kTilePx = 128;
// Pixels are projected exactly at nodes this far apart, bilinearly between.
constexpr int kNodePx = 16;
constexpr int kNodes = kTilePx / kNodePx;
constexpr double kNoNode = -1e30;  // a node the frame does not see
// The blend's weight: (1 - (r / r_corner)^2)^6, none beyond kFeatherReach
// of the image's radius (where it has fallen under 0.3 %).
constexpr double kFeatherReach = 0.8;
// A tile blends at most this many frames, the nearest: more than a seam's
// worth of passes over one spot.
constexpr size_t kFramesPerTile = 48;

// Bilinear RGB at pixel (u, v); false outside the image.
bool Sample(const ImageRgb8& im, double u, double v, float rgb[3]) {
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  if (i < 0 || j < 0 || i + 1 >= im.width || j + 1 >= im.height) return false;
  const float a = static_cast<float>(u - i), b = static_cast<float>(v - j);
  const std::uint8_t* p00 = im.Pixel(i, j);
  const std::uint8_t* p10 = im.Pixel(i + 1, j);
  const std::uint8_t* p01 = im.Pixel(i, j + 1);
  const std::uint8_t* p11 = im.Pixel(i + 1, j + 1);
  for (int c = 0; c < 3; ++c)
    rgb[c] =
        (1 - a) * (1 - b) * p00[c] + a * (1 - b) * p10[c] + (1 - a) * b * p01[c] + a * b * p11[c];
  return true;
}

}  // namespace

std::vector<MosaicFrame> MosaicFrames(const std::vector<FrameRecord>& frames,
                                      const std::vector<StampedPose>& world_from_cam,
                                      const PlanFrame& plan) {
  std::map<long long, const StampedPose*> by_time;
  for (const StampedPose& p : world_from_cam) by_time[std::llround(p.t_s * 1e6)] = &p;
  std::vector<MosaicFrame> out;
  for (const FrameRecord& f : frames) {
    const auto it = by_time.find(std::llround(f.t_s * 1e6));
    if (it == by_time.end()) continue;
    const Rigid3d plan_from_cam = plan.plan_from_world * it->second->world_from_sensor;
    out.push_back({f.index, f.file, plan_from_cam.Inverse(), plan_from_cam.translation.head<2>()});
  }
  return out;
}

double FrameReachM(const std::vector<MosaicFrame>& frames, const CameraModel& camera,
                   const HeightField& deck) {
  std::vector<double> h;
  for (const MosaicFrame& f : frames) {
    const Eigen::Vector3d c = f.cam_from_plan.Inverse().translation;
    h.push_back(c.z() - deck.At(c.x(), c.y()));
  }
  if (h.empty()) return 0.0;
  const Eigen::Vector3d corner = camera.Unproject({0.0, 0.0});
  return std::abs(Median(h)) * std::hypot(corner.x(), corner.y()) / std::abs(corner.z());
}

namespace {

// One tile of the plan: its first pixel and size, and the plan's geometry.
struct Tile {
  const PlanExtent& extent;
  double px_m;
  int tx, ty, tw, th;
  // The plan point of the tile's pixel (i, j), at the pixel's centre.
  Eigen::Vector2d Point(double i, double j) const {
    return {extent.min_x + (tx + i + 0.5) * px_m, extent.max_y - (ty + j + 0.5) * px_m};
  }
};

// The frames that may see a tile: within `reach` of its centre, nearest first.
std::vector<size_t> TileFrames(const std::vector<MosaicFrame>& frames,
                               const Eigen::Vector2d& centre, double reach) {
  std::vector<std::pair<double, size_t>> near;
  for (size_t n = 0; n < frames.size(); ++n) {
    const double d = (frames[n].centre - centre).norm();
    if (d <= reach) near.push_back({d, n});
  }
  std::sort(near.begin(), near.end());
  if (near.size() > kFramesPerTile) near.resize(kFramesPerTile);
  std::vector<size_t> out;
  for (const auto& [d, n] : near) out.push_back(n);
  return out;
}

// The image position of the tile's nodes in one frame (kNoNode where the
// frame does not see the deck there).
void ProjectNodes(const Rigid3d& cam_from_plan, const CameraModel& camera, const HeightField& deck,
                  const Tile& tile, std::vector<Eigen::Vector2d>* node) {
  for (int b = 0; b <= kNodes; ++b) {
    for (int a = 0; a <= kNodes; ++a) {
      const Eigen::Vector2d xy = tile.Point(a * kNodePx, b * kNodePx);
      const Eigen::Vector3d in_cam =
          cam_from_plan * Eigen::Vector3d(xy.x(), xy.y(), deck.At(xy.x(), xy.y()));
      const std::optional<Eigen::Vector2d> p =
          in_cam.z() > 0.0 ? camera.Project(in_cam) : std::nullopt;
      (*node)[b * (kNodes + 1) + a] = p ? *p : Eigen::Vector2d(kNoNode, kNoNode);
    }
  }
}

// One frame's feathered contribution to the tile's sums, each pixel's image
// position bilinear between the nodes (the lens and the deck's heights vary
// slowly over a node's span).
void BlendFrame(const ImageRgb8& image, const std::vector<Eigen::Vector2d>& node,
                const CameraModel& camera, double inv_corner_sq, const Tile& tile,
                std::vector<float>* acc, std::vector<float>* wsum) {
  for (int j = 0; j < tile.th; ++j) {
    const int b = j / kNodePx;
    const double fb = static_cast<double>(j - b * kNodePx) / kNodePx;
    for (int i = 0; i < tile.tw; ++i) {
      const int a = i / kNodePx;
      const double fa = static_cast<double>(i - a * kNodePx) / kNodePx;
      const Eigen::Vector2d& n00 = node[b * (kNodes + 1) + a];
      const Eigen::Vector2d& n10 = node[b * (kNodes + 1) + a + 1];
      const Eigen::Vector2d& n01 = node[(b + 1) * (kNodes + 1) + a];
      const Eigen::Vector2d& n11 = node[(b + 1) * (kNodes + 1) + a + 1];
      if (n00.x() == kNoNode || n10.x() == kNoNode || n01.x() == kNoNode || n11.x() == kNoNode)
        continue;
      const Eigen::Vector2d uv =
          (1 - fa) * (1 - fb) * n00 + fa * (1 - fb) * n10 + (1 - fa) * fb * n01 + fa * fb * n11;
      const double du = uv.x() - camera.cx, dv = uv.y() - camera.cy;
      const double r2 = (du * du + dv * dv) * inv_corner_sq;
      if (r2 > kFeatherReach * kFeatherReach) continue;
      float rgb[3];
      if (!Sample(image, uv.x(), uv.y(), rgb)) continue;
      const double f = 1.0 - r2, f2 = f * f;
      const float w = static_cast<float>(f2 * f2 * f2);
      const size_t k = static_cast<size_t>(j) * kTilePx + i;
      for (int c = 0; c < 3; ++c) (*acc)[3 * k + c] += w * rgb[c];
      (*wsum)[k] += w;
    }
  }
}

// The tile's blended pixels into the mosaic.
void WriteTile(const std::vector<float>& acc, const std::vector<float>& wsum, const Tile& tile,
               Mosaic* m) {
  for (int j = 0; j < tile.th; ++j) {
    for (int i = 0; i < tile.tw; ++i) {
      const size_t k = static_cast<size_t>(j) * kTilePx + i;
      if (wsum[k] <= 0.0f) continue;
      const size_t out = static_cast<size_t>(tile.ty + j) * m->image.width + tile.tx + i;
      m->covered[out] = 1;
      for (int c = 0; c < 3; ++c)
        m->image.data[3 * out + c] =
            static_cast<std::uint8_t>(std::clamp(acc[3 * k + c] / wsum[k] + 0.5f, 0.0f, 255.0f));
    }
  }
}

// The frames a column of tiles needs, decoded once (or taken from `held`).
class FrameImages {
 public:
  FrameImages(const std::filesystem::path& camera_dir, const std::vector<MosaicFrame>& frames,
              const HeldImages* held)
      : dir_(camera_dir), frames_(frames), held_(held) {}
  Expected<const ImageRgb8*> Get(size_t n) {
    const ImageRgb8* image = held_ != nullptr ? held_->Find(frames_[n].file) : nullptr;
    if (image != nullptr) return image;
    auto it = decoded_.find(n);
    if (it == decoded_.end()) {
      Expected<ImageRgb8> read = ReadPng(dir_ / frames_[n].file);
      if (!read.ok()) return read.status();
      it = decoded_.emplace(n, std::move(*read)).first;
    }
    return &it->second;
  }
  // Forgets the frames farther than `reach` along x from a column's centre.
  void KeepNear(double column_x, double reach) {
    for (auto it = decoded_.begin(); it != decoded_.end();)
      it = std::abs(frames_[it->first].centre.x() - column_x) > reach ? decoded_.erase(it)
                                                                      : std::next(it);
  }

 private:
  std::filesystem::path dir_;
  const std::vector<MosaicFrame>& frames_;
  const HeldImages* held_;
  std::map<size_t, ImageRgb8> decoded_;
};

}  // namespace

Expected<Mosaic> Orthomosaic(const std::filesystem::path& camera_dir,
                             const std::vector<MosaicFrame>& frames, const CameraModel& camera,
                             const HeightField& deck, const PlanExtent& extent, double px_m,
                             const HeldImages* held) {
  if (frames.empty()) return Status::Error("no frame with a fused pose to make the mosaic from");
  Mosaic m;
  const int width = std::max(1, static_cast<int>(std::ceil((extent.max_x - extent.min_x) / px_m)));
  const int height = std::max(1, static_cast<int>(std::ceil((extent.max_y - extent.min_y) / px_m)));
  m.image = ImageRgb8(width, height);
  m.covered.assign(static_cast<size_t>(width) * height, 0);
  // A little over the reach (a tilted camera sees farther on one side), and
  // half a tile's diagonal.
  const double reach =
      kFeatherReach * 1.2 * FrameReachM(frames, camera, deck) + 0.75 * kTilePx * px_m;
  const double r_corner = std::hypot(std::max(camera.cx, camera.width - camera.cx),
                                     std::max(camera.cy, camera.height - camera.cy));
  const double inv_corner_sq = 1.0 / (r_corner * r_corner);
  FrameImages images(camera_dir, frames, held);
  std::vector<float> acc(static_cast<size_t>(kTilePx) * kTilePx * 3),
      wsum(static_cast<size_t>(kTilePx) * kTilePx);
  std::vector<Eigen::Vector2d> node((kNodes + 1) * (kNodes + 1));
  for (int tx = 0; tx < width; tx += kTilePx) {
    const double column_x = extent.min_x + (tx + 0.5 * kTilePx) * px_m;
    images.KeepNear(column_x, reach);
    for (int ty = 0; ty < height; ty += kTilePx) {
      const Tile tile{
          extent, px_m, tx, ty, std::min(kTilePx, width - tx), std::min(kTilePx, height - ty)};
      const Eigen::Vector2d centre(column_x, extent.max_y - (ty + 0.5 * kTilePx) * px_m);
      std::fill(acc.begin(), acc.end(), 0.0f);
      std::fill(wsum.begin(), wsum.end(), 0.0f);
      for (size_t n : TileFrames(frames, centre, reach)) {
        const Rigid3d& cam_from_plan = frames[n].cam_from_plan;
        // The whole tile beyond the blend's reach in this frame: skipped.
        const Eigen::Vector3d tile_in_cam =
            cam_from_plan *
            Eigen::Vector3d(centre.x(), centre.y(), deck.At(centre.x(), centre.y()));
        if (tile_in_cam.z() <= 0.0) continue;
        const std::optional<Eigen::Vector2d> tile_px = camera.Project(tile_in_cam);
        const double tile_radius_px = 0.75 * kTilePx * px_m * camera.fx / tile_in_cam.z();
        if (tile_px && std::hypot(tile_px->x() - camera.cx, tile_px->y() - camera.cy) >
                           kFeatherReach * r_corner + 1.2 * tile_radius_px)
          continue;
        Expected<const ImageRgb8*> image = images.Get(n);
        if (!image.ok()) return image.status();
        ProjectNodes(cam_from_plan, camera, deck, tile, &node);
        BlendFrame(**image, node, camera, inv_corner_sq, tile, &acc, &wsum);
      }
      WriteTile(acc, wsum, tile, &m);
    }
  }
  return m;
}

}  // namespace trisense::core
