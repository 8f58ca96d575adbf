#include "core/vo/features.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/features2d.hpp>

namespace trisense::core {

void Features::BuildGrid(int width, int height) {
  cols_ = static_cast<int>(std::ceil(width / kCellPx));
  rows_ = static_cast<int>(std::ceil(height / kCellPx));
  cells_.assign(static_cast<size_t>(cols_) * rows_, {});
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const int cx = std::clamp(static_cast<int>(keypoints[i].pt.x / kCellPx), 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(keypoints[i].pt.y / kCellPx), 0, rows_ - 1);
    cells_[static_cast<size_t>(cy) * cols_ + cx].push_back(static_cast<int>(i));
  }
}

std::vector<int> Features::InRadius(const Eigen::Vector2d& pixel, double radius_px, int min_level,
                                    int max_level) const {
  std::vector<int> out;
  const int x0 = std::max(0, static_cast<int>(std::floor((pixel.x() - radius_px) / kCellPx)));
  const int x1 =
      std::min(cols_ - 1, static_cast<int>(std::floor((pixel.x() + radius_px) / kCellPx)));
  const int y0 = std::max(0, static_cast<int>(std::floor((pixel.y() - radius_px) / kCellPx)));
  const int y1 =
      std::min(rows_ - 1, static_cast<int>(std::floor((pixel.y() + radius_px) / kCellPx)));
  const double r2 = radius_px * radius_px;
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      for (int i : cells_[static_cast<size_t>(cy) * cols_ + cx]) {
        const cv::KeyPoint& kp = keypoints[i];
        if (kp.octave < min_level || kp.octave > max_level) continue;
        const double dx = kp.pt.x - pixel.x(), dy = kp.pt.y - pixel.y();
        if (dx * dx + dy * dy <= r2) out.push_back(i);
      }
    }
  }
  return out;
}

int DescriptorDistance(const std::uint8_t* a, const std::uint8_t* b) {
  int d = 0;
  for (int i = 0; i < 32; i += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

Features ExtractFeatures(const cv::Mat& gray, const CameraModel& camera,
                         const ExtractorOptions& o) {
  // Detect detect_ratio times the features wanted, then keep the strongest of each grid
  // cell up to its share, and fill the rest with the strongest left anywhere.
  thread_local cv::Ptr<cv::ORB> orb;
  const int budget = o.detect_ratio * o.features;
  if (!orb || orb->getMaxFeatures() != budget || orb->getNLevels() != o.levels ||
      orb->getScaleFactor() != static_cast<float>(o.scale_factor)) {
    orb = cv::ORB::create(budget, static_cast<float>(o.scale_factor), o.levels, 31, 0, 2,
                          cv::ORB::HARRIS_SCORE, 31, o.fast_threshold);
  }
  orb->setFastThreshold(o.fast_threshold);
  std::vector<cv::KeyPoint> detected;
  orb->detect(gray, detected);
  // A low-texture image (a trowelled deck, little contrast) does not fill
  // the detector's budget: detect again with the lower threshold.
  if (static_cast<int>(detected.size()) < budget && o.min_fast_threshold < o.fast_threshold) {
    orb->setFastThreshold(o.min_fast_threshold);
    orb->detect(gray, detected);
  }
  std::sort(detected.begin(), detected.end(),
            [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  const int cells = o.grid_cols * o.grid_rows;
  const int share = std::max(1, o.features / cells);
  std::vector<int> in_cell(cells, 0);
  std::vector<cv::KeyPoint> kept;
  std::vector<char> taken(detected.size(), 0);
  for (size_t i = 0; i < detected.size(); ++i) {
    const int cx = std::clamp(static_cast<int>(detected[i].pt.x * o.grid_cols / gray.cols), 0,
                              o.grid_cols - 1);
    const int cy = std::clamp(static_cast<int>(detected[i].pt.y * o.grid_rows / gray.rows), 0,
                              o.grid_rows - 1);
    if (in_cell[cy * o.grid_cols + cx] < share) {
      ++in_cell[cy * o.grid_cols + cx];
      kept.push_back(detected[i]);
      taken[i] = 1;
    }
  }
  for (size_t i = 0; i < detected.size() && static_cast<int>(kept.size()) < o.features; ++i) {
    if (!taken[i]) kept.push_back(detected[i]);
  }
  Features f;
  f.scale_factor = o.scale_factor;
  for (int l = 0; l < o.levels; ++l) f.level_sigma_.push_back(std::pow(o.scale_factor, l));
  orb->compute(gray, kept, f.descriptors);
  f.keypoints = std::move(kept);
  f.normalized.reserve(f.keypoints.size());
  for (const cv::KeyPoint& kp : f.keypoints)
    f.normalized.push_back(camera.PixelToNormalized({kp.pt.x, kp.pt.y}));
  f.BuildGrid(gray.cols, gray.rows);
  return f;
}

}  // namespace trisense::core
