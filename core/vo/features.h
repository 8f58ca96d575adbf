#pragma once
// ORB features of one image, spread over the image by a grid (so the pose
// and the map see the whole view, not its most textured corner), with their
// undistorted normalised coordinates and a grid index for radius searches.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/geometry/camera_model.h"
#include "core/io/option_keys.h"

namespace trisense::core {

struct ExtractorOptions {
  int features = 1000;  // keypoints kept per image
  int grid_cols = 8;    // spreading grid (features are balanced over its cells)
  int grid_rows = 6;
  int levels = 8;              // pyramid levels
  double scale_factor = 1.2;   // pyramid scale step
  int fast_threshold = 20;     // FAST threshold (ORB's default)
  int min_fast_threshold = 7;  // a second detection's, on a low-texture image (ORB-SLAM's)
  // Keypoints detected per keypoint kept. ORB keeps each pyramid level's
  // strongest corners of the whole image, so a low-contrast region beside
  // a textured one (a repair patch) gets none when this budget is tight;
  // at 4 it gets its share (straight_line at 0.9 m camera height, 100
  // seeds from 9700: 96 tracked surveys at 2, 100 at 4).
  int detect_ratio = 4;
  // Half-width of the window that refines the first pyramid level's corners
  // to a fraction of a pixel (cv::cornerSubPix); 0: whole pixels.
  int subpixel_window = 3;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"features", "", "keypoints kept per image", 50, 20000}, o.features);
    v({"grid_cols", "", "columns of the grid features are balanced over", 1, 64}, o.grid_cols);
    v({"grid_rows", "", "rows of that grid", 1, 64}, o.grid_rows);
    v({"levels", "", "pyramid levels", 1, 16}, o.levels);
    v({"scale_factor", "", "pyramid scale step", 1.05, 2.0}, o.scale_factor);
    v({"fast_threshold", "", "FAST corner threshold (grey levels)", 1, 100}, o.fast_threshold);
    v({"min_fast_threshold", "",
       "FAST threshold of a second detection when the first finds fewer than "
       "`detect_ratio` x `features` keypoints (a low-texture image)",
       1, 100},
      o.min_fast_threshold);
    v({"detect_ratio", "",
       "keypoints detected per keypoint kept (the grid then picks the kept ones)", 1, 16},
      o.detect_ratio);
    v({"subpixel_window", "px",
       "half-width of the window refining the first level's corners to a fraction of a pixel "
       "(0: whole pixels)",
       0, 10},
      o.subpixel_window);
  }
  Status Check() const {
    TS_RETURN_IF_ERROR(CheckOptions(*this));
    if (min_fast_threshold > fast_threshold)
      return Status::Error("min_fast_threshold: must be at most fast_threshold (" +
                           std::to_string(fast_threshold) + ")");
    return Status::Ok();
  }
};

struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;                      // one 32-byte row per keypoint
  std::vector<Eigen::Vector2d> normalized;  // undistorted x/z, y/z per keypoint
  // Per keypoint: on something standing off the deck's surface (a plate), as
  // the caller marked it (AddFrame's mask); empty: none marked.
  std::vector<char> off_surface;
  double scale_factor = 1.2;

  size_t size() const { return keypoints.size(); }
  const std::uint8_t* Descriptor(size_t i) const {
    return descriptors.ptr<std::uint8_t>(static_cast<int>(i));
  }
  // Pixel standard deviation of keypoint i's position (grows with its pyramid level).
  double SigmaPx(size_t i) const { return level_sigma_[keypoints[i].octave]; }
  std::vector<double> level_sigma_;  // scale_factor^level
  // Calls visit(i) for each keypoint i within `radius_px` of `pixel` on
  // pyramid levels [min_level, max_level], grid cell by grid cell (in each,
  // by index).
  template <typename Visit>
  void ForEachInRadius(const Eigen::Vector2d& pixel, double radius_px, int min_level, int max_level,
                       Visit&& visit) const {
    const int x0 = std::max(0, static_cast<int>(std::floor((pixel.x() - radius_px) / kCellPx)));
    const int x1 =
        std::min(cols_ - 1, static_cast<int>(std::floor((pixel.x() + radius_px) / kCellPx)));
    const int y0 = std::max(0, static_cast<int>(std::floor((pixel.y() - radius_px) / kCellPx)));
    const int y1 =
        std::min(rows_ - 1, static_cast<int>(std::floor((pixel.y() + radius_px) / kCellPx)));
    if (x0 > x1) return;
    const double r2 = radius_px * radius_px;
    for (int cy = y0; cy <= y1; ++cy) {
      // A row's cells x0..x1 are one run of the grid's entries.
      const size_t row = static_cast<size_t>(cy) * cols_;
      for (int e = cell_start_[row + x0]; e < cell_start_[row + x1 + 1]; ++e) {
        const GridEntry& g = grid_[e];
        if (g.octave < min_level || g.octave > max_level) continue;
        const double dx = g.x - pixel.x(), dy = g.y - pixel.y();
        if (dx * dx + dy * dy <= r2) visit(g.index);
      }
    }
  }

  // Radius-search grid, built by Extract.
  void BuildGrid(int width, int height);
  static constexpr double kCellPx = 16.0;
  int cols_ = 0, rows_ = 0;

 private:
  // The keypoints by grid cell (row-major), each cell's by index: cell c's
  // are grid_[cell_start_[c] .. cell_start_[c + 1]), with what the search
  // reads of them side by side.
  struct GridEntry {
    float x, y;
    int octave;
    int index;
  };
  std::vector<int> cell_start_;
  std::vector<GridEntry> grid_;
};

Features ExtractFeatures(const cv::Mat& gray, const CameraModel& camera,
                         const ExtractorOptions& options);

// Hamming distance of two 32-byte ORB descriptors.
int DescriptorDistance(const std::uint8_t* a, const std::uint8_t* b);

// The nearest and second-nearest descriptor distances among candidates, for
// the ratio test: a match counts when the nearest is close enough and
// clearly nearer than the next.
struct NearestTwo {
  int best = 256, second = 256;
  int index = -1;  // the nearest candidate

  void Offer(int distance, int candidate) {
    if (distance < best) {
      second = best;
      best = distance;
      index = candidate;
    } else if (distance < second) {
      second = distance;
    }
  }
  bool Accept(int max_distance, double ratio) const {
    return index >= 0 && best <= max_distance && best <= ratio * second;
  }
};

}  // namespace trisense::core
