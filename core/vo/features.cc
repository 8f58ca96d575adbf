#include "core/vo/features.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace trisense::core {

void Features::BuildGrid(int width, int height) {
  cols_ = static_cast<int>(std::ceil(width / kCellPx));
  rows_ = static_cast<int>(std::ceil(height / kCellPx));
  std::vector<int> cell_of(keypoints.size());
  cell_start_.assign(static_cast<size_t>(cols_) * rows_ + 1, 0);
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const int cx = std::clamp(static_cast<int>(keypoints[i].pt.x / kCellPx), 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(keypoints[i].pt.y / kCellPx), 0, rows_ - 1);
    cell_of[i] = cy * cols_ + cx;
    ++cell_start_[cell_of[i] + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  grid_.resize(keypoints.size());
  std::vector<int> next(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const cv::KeyPoint& kp = keypoints[i];
    grid_[next[cell_of[i]]++] = {kp.pt.x, kp.pt.y, kp.octave, static_cast<int>(i)};
  }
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
  // The pyramid's first level to a fraction of a pixel (FAST corners are
  // whole pixels): long-deck surveys drift half as much so.
  if (o.subpixel_window > 0) {
    std::vector<cv::Point2f> pts;
    std::vector<size_t> idx;
    for (size_t i = 0; i < kept.size(); ++i) {
      if (kept[i].octave != 0) continue;
      pts.push_back(kept[i].pt);
      idx.push_back(i);
    }
    if (!pts.empty()) {
      cv::cornerSubPix(gray, pts, cv::Size(o.subpixel_window, o.subpixel_window), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.01));
      // A corner that wandered a pixel or more was not one to refine.
      for (size_t k = 0; k < idx.size(); ++k) {
        if (cv::norm(pts[k] - kept[idx[k]].pt) < 1.0f) kept[idx[k]].pt = pts[k];
      }
    }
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
